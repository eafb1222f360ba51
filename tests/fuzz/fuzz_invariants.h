#pragma once
// Checks every fuzz target makes on what it got back, beyond "did not crash": a finding that
// points outside its file would crash or garble the reports that render it.

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr::fuzz {

/// Aborts with a message (libFuzzer then saves the input) when `condition` is false.
inline void Require(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "fuzz: invariant violated: %s\n", what);
  std::abort();
}

/// A valid span lies in a file of `sources`, with begin <= end <= the file's size.
inline void CheckSpan(const Span& span, const SourceManager& sources, const char* what) {
  if (!span.valid()) return;
  Require(span.file < sources.size(), what);
  Require(span.begin <= span.end && span.end <= sources.file(span.file).text().size(), what);
}

/// CheckSpan for every span of every finding: primary, notes, fix, witness.
inline void CheckSpans(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources) {
  for (const Diagnostic& d : diagnostics) {
    CheckSpan(d.span, sources, "a finding's span lies in its file");
    for (const DiagnosticNote& note : d.notes) {
      CheckSpan(note.span, sources, "a note's span lies in its file");
    }
    if (d.fix) CheckSpan(d.fix->span, sources, "a fix's span lies in its file");
    for (const WitnessStep& step : d.witness) {
      CheckSpan(step.span, sources, "a witness step's span lies in its file");
    }
  }
}

}  // namespace lr::fuzz
