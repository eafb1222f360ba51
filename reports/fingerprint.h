#pragma once
/// Stable identities of findings, for SARIF `partialFingerprints` and baselines. A fingerprint
/// hashes the code, the file path, the message and the text of the finding's source line
/// (trimmed), not its line number, so it survives edits elsewhere in the file.

#include <string>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

/// 16 hex digits (FNV-1a, 64 bit).
std::string Fingerprint(const Diagnostic& diagnostic, const SourceManager& sources);

/// A path as SARIF and JUnit want it: relative to the working directory when inside it, with
/// forward slashes; otherwise a `file://` URI.
std::string ArtifactUri(const std::string& path);

}  // namespace lr
