#pragma once
/// JUnit XML for CI test views: one `testsuite` per model file, one `testcase` per model, one
/// `failure` per error-level finding (warnings and notes go to `system-out`).

#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/loader.h"

namespace lr {

std::string RenderJunit(const std::vector<Diagnostic>& diagnostics, const ModelSet& models);

}  // namespace lr
