# redocly lint's rules for docs/openapi.yaml: the recommended set, less the
# license rule (the repository states no license to name).
extends:
  - recommended
rules:
  info-license: off
