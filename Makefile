# The two quick-start commands are `make demo` and `make test`; each installs what is missing.
SHELL := /bin/bash
.PHONY: build test bench demo clean

build:
	@scripts/build.sh

test:
	@scripts/test.sh

bench:
	@scripts/bench.sh

demo:
	@scripts/demo.sh

clean:
	rm -rf build
