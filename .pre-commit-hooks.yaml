# pre-commit hooks (https://pre-commit.com), docs/ci.md. `lightrocks` must be on PATH
# (`language: system`); the hooks get the staged model files and check them with the model
# roots of lightrocks.toml as context.
- id: lightrocks-fmt
  name: lightrocks fmt --check
  description: Fails when a model file is not in the canonical layout, and prints the diff.
  entry: lightrocks fmt --check
  language: system
  files: \.(cd|action|skill|task|process|workcell)$
- id: lightrocks-check
  name: lightrocks check
  description: Parses, resolves and checks the staged model files (exit 1 on errors).
  entry: lightrocks check
  language: system
  files: \.(cd|action|skill|task|process|workcell)$
