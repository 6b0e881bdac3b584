# Redocly CLI's configuration for the OpenAPI document (tests/tools/openapi_lint_test.sh runs
# `redocly lint --config server/http/redocly.yaml` on the document a live server serves).
# The whole `recommended` ruleset; a rule is switched off or changed only with its reason here.
extends:
  - recommended
rules:
  # The repository carries no licence file yet, so the document names none rather than guess
  # one; switch this back on with `info.license` once the project has chosen its licence.
  info-license: off
