# The two quick-start commands are `make demo` and `make test`; each installs what is missing.
SHELL := /bin/bash
.PHONY: build test bench fuzz soak demo clean

build:
	@bash scripts/build.sh

test:
	@bash scripts/test.sh

bench:
	@bash scripts/bench.sh

fuzz:
	@bash scripts/fuzz.sh

soak:
	@bash scripts/soak.sh

# make demo PLANNER=policy|frontier (policy, the shipped trained model, by default),
# POSE_SOURCE=lio|ground_truth (lio by default: lio_node gives the pose the stack maps and plans with).
demo:
	@PLANNER=$(PLANNER) POSE_SOURCE=$(POSE_SOURCE) bash scripts/demo.sh

clean:
	rm -rf build
