# The paper's full method at the paper's scale: the Fig. 2 network (models/paper.yaml, 60 M
# weights, 256 x 256 maps), RND + beta, Table I. Kept for reference: a GPU-sized run, far beyond
# two CPU cores (the replay's uint8 frames alone take 6.9 GB per 1e5 transitions).
model_card: models/paper.yaml
iterations: 400000
beta_consistency: true
rnd: true
