# GitHub Action (composite): `lightrocks check` on every run; on a pull request also
# `lightrocks diff` between the pull request's base and the checked-out head, its Markdown posted
# as a comment on the pull request and its SARIF (with each result's baselineState) uploaded to
# code scanning. docs/ci.md has an example workflow and every input.
name: lightrocks
description: >-
  Check LightRocks robot assembly models before they reach a robot, and show what a pull request
  changes: new and fixed findings, semantic changes and the nets it reaches.
branding:
  icon: check-circle
  color: orange

inputs:
  paths:
    description: >-
      Model files or folders, separated by spaces, such as `models`. Empty: `check` checks the
      whole repository (as `lightrocks check` does), `diff` compares the roots of
      lightrocks.toml.
    required: false
    default: ""
  workcell:
    description: A workcell file; `diff` then compares its taught poses and motions too.
    required: false
    default: ""
  config:
    description: A configuration file instead of lightrocks.toml.
    required: false
    default: ""
  base:
    description: "The revision `diff` compares with. Empty on a pull request: its base commit."
    required: false
    default: ""
  lightrocks:
    description: The lightrocks executable (a name on PATH or a path).
    required: false
    default: lightrocks
  upload-sarif:
    description: "Upload the SARIF to code scanning (needs `security-events: write`)."
    required: false
    default: "true"
  comment:
    description: "Post the diff as a pull-request comment (needs `pull-requests: write`)."
    required: false
    default: "true"
  werror:
    description: New warnings fail the run too.
    required: false
    default: "false"
  github-token:
    description: The token that posts the comment.
    required: false
    default: ${{ github.token }}

outputs:
  status:
    description: 0 when the models (or the change) pass, 1 when they fail, 2 on a usage error.
    value: ${{ steps.lightrocks.outputs.status }}
  markdown:
    description: The diff as Markdown (pull requests), the file's path.
    value: ${{ steps.lightrocks.outputs.markdown }}
  sarif:
    description: The SARIF file that was written.
    value: ${{ steps.lightrocks.outputs.sarif }}

runs:
  using: composite
  steps:
    - name: lightrocks check and diff
      id: lightrocks
      shell: bash
      env:
        LIGHTROCKS: ${{ inputs.lightrocks }}
        LIGHTROCKS_PATHS: ${{ inputs.paths }}
        LIGHTROCKS_WORKCELL: ${{ inputs.workcell }}
        LIGHTROCKS_CONFIG: ${{ inputs.config }}
        LIGHTROCKS_WERROR: ${{ inputs.werror }}
        LIGHTROCKS_BASE: ${{ inputs.base || github.event.pull_request.base.sha }}
        LIGHTROCKS_OUT: ${{ runner.temp }}
      run: |
        set -u
        read -r -a paths <<< "$LIGHTROCKS_PATHS"
        common=()
        [ -n "$LIGHTROCKS_CONFIG" ] && common+=(--config "$LIGHTROCKS_CONFIG")
        [ "$LIGHTROCKS_WERROR" = "true" ] && common+=(--werror)
        if [ -z "$LIGHTROCKS_BASE" ]; then
          # Not a pull request: the whole library, as code scanning results.
          status=0
          "$LIGHTROCKS" check "${paths[@]}" "${common[@]}" --format sarif \
            -o "$LIGHTROCKS_OUT/lightrocks.sarif" || status=$?
          "$LIGHTROCKS" check "${paths[@]}" "${common[@]}" || true
          echo "sarif=$LIGHTROCKS_OUT/lightrocks.sarif" >> "$GITHUB_OUTPUT"
        else
          # A pull request: what the change does. The base commit must be in the clone
          # (actions/checkout with `fetch-depth: 0`, or fetched here).
          git cat-file -e "$LIGHTROCKS_BASE^{commit}" 2>/dev/null ||
            git fetch --no-tags --depth=1 origin "$LIGHTROCKS_BASE"
          [ -n "$LIGHTROCKS_WORKCELL" ] && common+=(--workcell "$LIGHTROCKS_WORKCELL")
          status=0
          "$LIGHTROCKS" diff "$LIGHTROCKS_BASE" HEAD "${paths[@]}" "${common[@]}" \
            --also "markdown=$LIGHTROCKS_OUT/lightrocks-diff.md" \
            --also "sarif=$LIGHTROCKS_OUT/lightrocks.sarif" || status=$?
          if [ -f "$LIGHTROCKS_OUT/lightrocks-diff.md" ]; then
            echo "markdown=$LIGHTROCKS_OUT/lightrocks-diff.md" >> "$GITHUB_OUTPUT"
            cat "$LIGHTROCKS_OUT/lightrocks-diff.md" >> "$GITHUB_STEP_SUMMARY"
          fi
          [ -f "$LIGHTROCKS_OUT/lightrocks.sarif" ] &&
            echo "sarif=$LIGHTROCKS_OUT/lightrocks.sarif" >> "$GITHUB_OUTPUT"
        fi
        echo "status=$status" >> "$GITHUB_OUTPUT"

    - name: Upload SARIF to code scanning
      if: ${{ always() && inputs.upload-sarif == 'true' && steps.lightrocks.outputs.sarif != '' }}
      uses: github/codeql-action/upload-sarif@v3
      with:
        sarif_file: ${{ steps.lightrocks.outputs.sarif }}
        category: lightrocks

    - name: Comment on the pull request
      if: >-
        ${{ always() && inputs.comment == 'true' && github.event_name == 'pull_request' &&
            steps.lightrocks.outputs.markdown != '' }}
      shell: bash
      env:
        GH_TOKEN: ${{ inputs.github-token }}
        PULL_REQUEST: ${{ github.event.pull_request.number }}
        MARKDOWN: ${{ steps.lightrocks.outputs.markdown }}
      run: |
        # One comment per pull request, edited on every push.
        gh pr comment "$PULL_REQUEST" --edit-last --body-file "$MARKDOWN" 2>/dev/null ||
          gh pr comment "$PULL_REQUEST" --body-file "$MARKDOWN"

    - name: Fail when the models or the change fail
      if: ${{ always() }}
      shell: bash
      env:
        STATUS: ${{ steps.lightrocks.outputs.status }}
      run: exit "${STATUS:-2}"
