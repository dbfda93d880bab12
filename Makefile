# The two quick-start commands are `make demo` and `make test`; each installs what is missing.
SHELL := /bin/bash
.PHONY: build test bench demo clean

build:
	@bash scripts/build.sh

test:
	@bash scripts/test.sh

bench:
	@bash scripts/bench.sh

demo:
	@bash scripts/demo.sh

clean:
	rm -rf build
