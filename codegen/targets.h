#pragma once
// The targets (one per file) and helpers they share; only generators.cc lists them.

#include <string>

#include "codegen/generator.h"

namespace lr {

const Generator& CppGenerator();
const Generator& DotGenerator();
const Generator& JavaGenerator();
const Generator& PromelaGenerator();
const Generator& ScxmlGenerator();

/// `assembly/screwing/ScrewAssembly.scxml` for `assembly.screwing.ScrewAssembly`.
std::string QualifiedPath(const ModelSymbol& model, const std::string& extension);

}  // namespace lr
