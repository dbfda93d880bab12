# Table II "DBD3QNN": the paper's method (Algorithm 1, Table I) on the compact card, no RND, no
# beta-consistency. Every key not given here keeps TrainerConfig's default (Table I).
model_card: models/compact.yaml
iterations: 400000
beta_consistency: false
rnd: false
