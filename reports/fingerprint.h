#pragma once
/// Stable identities of findings, for SARIF `partialFingerprints` and baselines. A fingerprint
/// hashes the code, the file path, the message and the text of the finding's source line
/// (trimmed), not its line number, so it survives edits elsewhere in the file.

#include <string>
#include <string_view>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

/// 16 hex digits (FNV-1a, 64 bit).
std::string Fingerprint(const Diagnostic& diagnostic, const SourceManager& sources);

/// The same from its parts: the finding's code and message, and for a finding with a span the
/// path it is shown with and the text of its first line (null path: no span). `diff` names a
/// renamed file's finding by its new path this way.
std::string Fingerprint(Code code, const std::string* path, std::string_view line,
                        std::string_view message);

/// `line` without the blanks and tabs at either end, as fingerprints hash it.
std::string_view TrimBlanks(std::string_view line);

/// A path as SARIF and JUnit want it: relative to the working directory when inside it, with
/// forward slashes; otherwise a `file://` URI.
std::string ArtifactUri(const std::string& path);

}  // namespace lr
