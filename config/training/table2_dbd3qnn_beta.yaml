# Table II "DBD3QNN + beta": with beta-consistency while acting (eq. 7, 0.001 -> 0.05 over 2e5).
model_card: models/compact.yaml
iterations: 400000
beta_consistency: true
rnd: false
