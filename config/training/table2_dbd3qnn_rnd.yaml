# Table II "DBD3QNN-RND": with the RND intrinsic reward on the next depth stack (eq. 6).
model_card: models/compact.yaml
iterations: 400000
beta_consistency: false
rnd: true
