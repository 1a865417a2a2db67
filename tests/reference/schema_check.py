#!/usr/bin/env python3
"""Cross-check of `study schema` with a full JSON Schema implementation.

The integration test tests/it/cli_schema.rs validates the shipped study files
with a small validator of the keywords `study schema` emits; this script checks
the same with the `jsonschema` package (Draft 2020-12): the schema is itself a
valid schema, every shipped study validates, and a misspelt key is flagged.

    study schema > /tmp/study.schema.json
    python3 tests/reference/schema_check.py /tmp/study.schema.json studies/*.toml
"""
import json
import sys
import tomllib

import jsonschema


def main() -> int:
    schema = json.load(open(sys.argv[1]))
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    failed = 0
    for path in sys.argv[2:]:
        with open(path, "rb") as f:
            study = tomllib.load(f)
        errors = [e.message for e in validator.iter_errors(study)]
        print(f"{path}: {len(errors)} error(s) {errors[:3]}")
        failed += bool(errors)
        study["study"]["episode"] = study["study"].pop("episodes")
        flagged = [e.message for e in validator.iter_errors(study)]
        print(f"{path} with `episode` misspelt: {flagged[:2]}")
        failed += not any("'episode' was unexpected" in m for m in flagged)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
