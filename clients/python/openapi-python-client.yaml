# openapi-python-client's configuration for clients/python (see .ci/clients, which
# regenerates the package from openapi/openapi.json and fails on any difference).
project_name_override: metrodyn-client
package_name_override: metrodyn_client
package_version_override: 0.1.0
# The generator formats its output with ruff (pinned in requirements-generate.txt), so that
# the same document always gives the same bytes.
post_hooks:
  - ruff check . --fix-only
  - ruff format .
