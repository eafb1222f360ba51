#!/usr/bin/env python3
"""The CI integrations (docs/ci.md): action.yml, ci/gitlab/lightrocks.gitlab-ci.yml and
.pre-commit-hooks.yaml parse, name only files that exist and options that `lightrocks` has, and
their scripts run: the Action's step and the GitLab jobs in a git repository built here from the
shipped models, the pre-commit hooks' entries on the shipped models.

Usage: ci_files_test.py SOURCE_DIR LIGHTROCKS_BINARY. Exit 0 passed, 1 failed, 77 skipped (no
PyYAML, or no git).
"""

import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ElementTree


def missing_tool(message):
    """A skip (77), or under CI (`CI=true`, unless `LR_ALLOW_MISSING_TOOLS=1`) a failure, as
    tests/missing_tool.h does for the C++ tests."""
    fails = os.environ.get("CI") == "true" and os.environ.get("LR_ALLOW_MISSING_TOOLS") != "1"
    print(("FAIL: " if fails else "skipped: ") + message)
    return 1 if fails else 77


try:
    import yaml
except ImportError:
    sys.exit(missing_tool("PyYAML is missing (Debian package python3-yaml)"))

SOURCE, BINARY = sys.argv[1], os.path.abspath(sys.argv[2])
FAILURES = []
MODEL_FILE = re.compile(r"\.(cd|action|skill|task|process|workcell)$")


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message)


def load(relative):
    path = os.path.join(SOURCE, relative)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return text, yaml.safe_load(text)


def run(command, cwd, env=None, shell=False):
    full = dict(os.environ)
    full.update(env or {})
    return subprocess.run(command, cwd=cwd, env=full, shell=shell, capture_output=True, text=True,
                          executable="/bin/bash" if shell else None)


def help_of(command):
    return run([BINARY, command, "--help"], SOURCE).stdout


def check_repository_paths(name, text):
    """Every path into this repository a file names (in its text, comments included) exists."""
    for match in re.finditer(r"(?<![\w$./-])((?:ci|docs|tools|bench|models|cli|pipeline|reports)/[\w./-]*\w)", text):
        path = match.group(1)
        check(os.path.exists(os.path.join(SOURCE, path)), f"{name} names `{path}`, which does not exist")


def check_options(name, script):
    """Every `--option` given to `lightrocks check` or `diff` in a script is one it has."""
    for line in script.replace("\\\n", " ").splitlines():
        for command in ("check", "diff"):
            found = re.search(r"(?:\$LIGHTROCKS|\"\$LIGHTROCKS\"|lightrocks)\s+" + command + r"\b(.*)", line)
            if not found:
                continue
            usage = help_of(command)
            for option in re.findall(r"(?<![\w-])(--[a-z][a-z-]*)", found.group(1)):
                check(option in usage, f"{name}: `lightrocks {command}` has no option `{option}`")


def models_repository(folder):
    """A git repository of the shipped models with two commits: the models, then a dropped
    transition in Screwing.skill (a new error)."""
    shutil.copytree(os.path.join(SOURCE, "models"), os.path.join(folder, "models"))
    shutil.copy(os.path.join(SOURCE, "lightrocks.toml"), folder)
    git = ["git", "-C", folder, "-c", "user.name=test", "-c", "user.email=test@example.invalid",
           "-c", "commit.gpgsign=false", "-c", "core.hooksPath=/dev/null"]
    subprocess.run(git + ["init", "-q"], check=True)
    subprocess.run(git + ["add", "-A"], check=True)
    subprocess.run(git + ["commit", "-q", "-m", "models"], check=True)
    skill = os.path.join(folder, "models/assembly/screwing/Screwing.skill")
    with open(skill, encoding="utf-8") as f:
        text = f.read()
    with open(skill, "w", encoding="utf-8") as f:
        f.write(text.replace("  release -> back (angle = 90 deg);\n", ""))
    subprocess.run(git + ["commit", "-q", "-am", "drop a transition"], check=True)
    return subprocess.run(git + ["rev-parse", "HEAD~1"], check=True, capture_output=True,
                          text=True).stdout.strip()


def outputs(path):
    values = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            key, _, value = line.rstrip("\n").partition("=")
            values[key] = value
    return values


def test_action(scratch):
    text, action = load("action.yml")
    check_repository_paths("action.yml", text)
    check(action["runs"]["using"] == "composite", "action.yml is not a composite action")
    steps = action["runs"]["steps"]
    check(any(str(s.get("uses", "")).startswith("github/codeql-action/upload-sarif@") for s in steps),
          "action.yml does not upload SARIF with github/codeql-action/upload-sarif")
    check(any("gh pr comment" in s.get("run", "") for s in steps),
          "action.yml does not comment on the pull request")
    for s in steps:
        check("${{" not in s.get("run", ""), f"step `{s.get('name')}` expands expressions in its script")
        check_options("action.yml", s.get("run", ""))
    inputs = set(action["inputs"])
    for match in re.finditer(r"inputs\.([\w-]+)", text):
        check(match.group(1) in inputs, f"action.yml uses input `{match.group(1)}` it does not declare")
    # The main step, as the runner runs it, on a pull request and on a push.
    main = next(s for s in steps if s.get("id") == "lightrocks")
    repository = os.path.join(scratch, "action")
    os.makedirs(repository)
    base = models_repository(repository)
    for event, base_sha in (("pull_request", base), ("push", "")):
        out_dir = os.path.join(scratch, "action-" + event)
        os.makedirs(out_dir)
        env = {"LIGHTROCKS": BINARY, "LIGHTROCKS_PATHS": "models", "LIGHTROCKS_WORKCELL": "",
               "LIGHTROCKS_CONFIG": "", "LIGHTROCKS_WERROR": "false", "LIGHTROCKS_BASE": base_sha,
               "LIGHTROCKS_OUT": out_dir, "GITHUB_OUTPUT": os.path.join(out_dir, "output"),
               "GITHUB_STEP_SUMMARY": os.path.join(out_dir, "summary")}
        result = run(main["run"], repository, env, shell=True)
        check(result.returncode == 0, f"the Action's step failed on a {event}: {result.stderr}")
        values = outputs(env["GITHUB_OUTPUT"])
        # The dropped transition is a new error (LR404): status 1 in both events.
        check(values.get("status") == "1", f"the Action's status on a {event} is {values.get('status')}, not 1")
        check(os.path.isfile(values.get("sarif", "")), f"the Action wrote no SARIF on a {event}")
        if event == "pull_request":
            markdown = values.get("markdown", "")
            check(os.path.isfile(markdown), "the Action wrote no Markdown on a pull request")
            if os.path.isfile(markdown):
                with open(markdown, encoding="utf-8") as f:
                    body = f.read()
                check("<details>" in body and "LR404" in body, "the Action's Markdown lacks the new LR404")
            with open(values["sarif"], encoding="utf-8") as f:
                states = {r.get("baselineState") for r in json.load(f)["runs"][0]["results"]}
            check("new" in states, "the pull request's SARIF has no new result")


def test_gitlab(scratch):
    text, template = load("ci/gitlab/lightrocks.gitlab-ci.yml")
    check_repository_paths("the GitLab template", text)
    job = template["lightrocks-check"]
    check(job["artifacts"]["reports"].get("junit") == "lightrocks-junit.xml", "no JUnit report")
    check(job["artifacts"]["reports"].get("codequality") == "gl-code-quality-report.json",
          "no code-quality report")
    for name in ("lightrocks-check", "lightrocks-diff"):
        check_options(name, "\n".join(template[name]["script"]))
    repository = os.path.join(scratch, "gitlab")
    os.makedirs(repository)
    base = models_repository(repository)
    env = {"LIGHTROCKS": BINARY, "LIGHTROCKS_PATHS": "models", "LIGHTROCKS_WORKCELL": "",
           "CI_MERGE_REQUEST_DIFF_BASE_SHA": base, "CI_MERGE_REQUEST_TARGET_BRANCH_NAME": "main"}
    for name, expected in (("lightrocks-check", 1), ("lightrocks-diff", 1)):
        script = "set -e\n" + "\n".join(template[name]["script"])
        result = run(script, repository, env, shell=True)
        check(result.returncode == expected,
              f"job {name} exited {result.returncode}, not {expected}: {result.stderr}")
    junit = ElementTree.parse(os.path.join(repository, "lightrocks-junit.xml")).getroot()
    check(junit.tag in ("testsuites", "testsuite"), "the JUnit report is no JUnit XML")
    with open(os.path.join(repository, "gl-code-quality-report.json"), encoding="utf-8") as f:
        issues = json.load(f)
    check(isinstance(issues, list) and any(i["check_name"] == "LR404" and i["severity"] == "critical"
                                           for i in issues), "the code-quality report lacks the LR404")
    for issue in issues:
        check(set(issue) == {"description", "check_name", "fingerprint", "severity", "location"}
              and set(issue["location"]) == {"path", "lines"} and "begin" in issue["location"]["lines"],
              f"code-quality issue of the wrong shape: {issue}")
        check(issue["severity"] in ("info", "minor", "major", "critical", "blocker"),
              f"code-quality severity `{issue['severity']}`")
    for artifact in template["lightrocks-diff"]["artifacts"]["paths"]:
        check(os.path.isfile(os.path.join(repository, artifact)), f"the diff job wrote no {artifact}")


def test_pre_commit():
    text, hooks = load(".pre-commit-hooks.yaml")
    check_repository_paths(".pre-commit-hooks.yaml", text)
    check({h["id"] for h in hooks} == {"lightrocks-fmt", "lightrocks-check"}, "the hooks are not fmt and check")
    # The shipped models pre-commit would pass: every model file but the faulty examples, which
    # lightrocks.toml excludes.
    files = []
    for folder, _, names in os.walk(os.path.join(SOURCE, "models")):
        for name in names:
            path = os.path.relpath(os.path.join(folder, name), SOURCE)
            if re.search(hooks[0]["files"], path) and not path.startswith("models/examples/faulty/"):
                files.append(path)
    check(len(files) > 50, "too few shipped model files")
    env = {"PATH": os.path.dirname(BINARY) + os.pathsep + os.environ.get("PATH", "")}
    for hook in hooks:
        check(hook["language"] == "system", f"hook {hook['id']} is not `language: system`")
        check(hook["entry"].split()[0] == "lightrocks", f"hook {hook['id']} does not run lightrocks")
        result = run(shlex.split(hook["entry"]) + sorted(files), SOURCE, env)
        check(result.returncode == 0,
              f"hook {hook['id']} fails on the shipped models: {result.stdout[-2000:]}{result.stderr[-2000:]}")
    # And it fails where it should: a faulty model.
    check_hook = next(h for h in hooks if h["id"] == "lightrocks-check")
    result = run(shlex.split(check_hook["entry"]) + ["models/examples/faulty/GripNoRetry.skill"], SOURCE, env)
    check(result.returncode == 1, "the check hook passes a faulty model")


def main():
    test_pre_commit()
    if shutil.which("git") is None:
        status = missing_tool("the Action and the GitLab jobs need git (Debian package git)")
        return 1 if FAILURES else status
    with tempfile.TemporaryDirectory(prefix="lr-ci-files-") as scratch:
        test_action(scratch)
        test_gitlab(scratch)
    print(f"{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
