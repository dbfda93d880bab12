# Table II "DBD3QNN-RND + beta": RND and beta-consistency, the paper's full method.
model_card: models/compact.yaml
iterations: 400000
beta_consistency: true
rnd: true
