# GitLab CI template for LightRocks models (docs/ci.md). Include it from .gitlab-ci.yml:
#
#   include:
#     - local: ci/gitlab/lightrocks.gitlab-ci.yml   # or `remote:` with this file's raw URL
#   variables:
#     LIGHTROCKS_PATHS: models
#
# `lightrocks-check` publishes the findings as a JUnit report (the pipeline's Tests tab) and as a
# code-quality report (the merge request's Code Quality widget, which compares it with the
# target branch's); on a merge request `lightrocks-diff` adds what the change does, as Markdown
# and JSON artifacts, and fails when it adds errors or crosses a `[diff]` gate of lightrocks.toml.
# The job image must provide `lightrocks` (LIGHTROCKS names it) and, for the diff, git.

variables:
  LIGHTROCKS: lightrocks
  LIGHTROCKS_PATHS: ""
  LIGHTROCKS_WORKCELL: ""

lightrocks-check:
  stage: test
  script:
    - status=0
    - $LIGHTROCKS check $LIGHTROCKS_PATHS --format junit -o lightrocks-junit.xml || status=$?
    - $LIGHTROCKS check $LIGHTROCKS_PATHS --format codequality -o gl-code-quality-report.json || true
    - $LIGHTROCKS check $LIGHTROCKS_PATHS || true
    - exit $status
  artifacts:
    when: always
    reports:
      junit: lightrocks-junit.xml
      codequality: gl-code-quality-report.json

lightrocks-diff:
  stage: test
  rules:
    - if: $CI_PIPELINE_SOURCE == "merge_request_event"
  variables:
    GIT_DEPTH: "0"
  script:
    - base="${CI_MERGE_REQUEST_DIFF_BASE_SHA:-$CI_MERGE_REQUEST_TARGET_BRANCH_SHA}"
    - git cat-file -e "$base^{commit}" || git fetch --no-tags origin "$CI_MERGE_REQUEST_TARGET_BRANCH_NAME"
    - workcell=""; if [ -n "$LIGHTROCKS_WORKCELL" ]; then workcell="--workcell $LIGHTROCKS_WORKCELL"; fi
    - status=0
    - $LIGHTROCKS diff "$base" HEAD $LIGHTROCKS_PATHS $workcell --also markdown=lightrocks-diff.md --also json=lightrocks-diff.json --also codequality=lightrocks-diff-codequality.json || status=$?
    - exit $status
  artifacts:
    when: always
    expose_as: lightrocks diff
    paths:
      - lightrocks-diff.md
      - lightrocks-diff.json
      - lightrocks-diff-codequality.json
