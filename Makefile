# The README's two commands: `make demo` (the viewer on the bundled demo
# episode) and `make test` (the whole suite). Both set up .venv themselves.
.PHONY: demo test setup lint bench

setup:
	@bash scripts/bootstrap.sh

demo: setup
	.venv/bin/review-app demo

lint: setup
	.venv/bin/ruff check review_app benchmarks tests
	.venv/bin/ruff format --check review_app benchmarks tests
	.venv/bin/mypy

test: lint
	.venv/bin/python -m pytest -q

bench: setup
	.venv/bin/review-app bench
