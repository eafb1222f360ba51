#include "analysis/scope.h"

#include <algorithm>
#include <set>

#include "analysis/internal/fix_edits.h"
#include "frontend/lexer.h"

namespace lr {

FileScope::FileScope(const SymbolTable& symbols, const ast::ModelFile& file,
                     const ModelSymbol* self, DiagnosticSink& sink, std::string_view text)
    : symbols_(symbols), sink_(sink), self_(self), file_(file), text_(text) {
  // The package the model is known by (its folder's, when the declaration contradicts it).
  package_ = self != nullptr ? self->package
                             : (file.package ? file.package->ToString() : std::string());
  imports_.reserve(file.imports.size());
  std::vector<const ast::Import*> singles_by_name;
  for (const ast::Import& import : file.imports) {
    ImportState state{&import};
    const std::string name = import.name.ToString();
    if (import.wildcard) {
      state.valid = symbols.PackageExists(name);
      if (!state.valid) {
        Diagnostic& d = sink.Report(Code::LR107, import.name.span,
                                    "package `" + name + "` has no models on the model path");
        if (symbols.FindModel(name) != nullptr) {
          d.help = "`" + name + "` is a model; import it with `import " + name + ";`";
          d.fix = internal::ReplaceFix(import.span, "import " + name + ";",
                                       "write `import " + name + ";`");
        }
      } else if (symbols.ModelsInPackage(name).empty()) {
        // A package of packages: nothing to import, but it exists. Treat as a missing model
        // package so that the user learns the wildcard is not recursive.
        Diagnostic& d = sink.Report(Code::LR107, import.name.span,
                                    "package `" + name + "` holds no models, only sub-packages");
        d.help = "a wildcard import does not include sub-packages; import them one by one";
        state.valid = false;
      }
    } else {
      state.model = symbols.FindModel(name);
      state.valid = state.model != nullptr;
      if (!state.valid) {
        std::string message = "import of `" + name + "`, which is not a model on the model path";
        Diagnostic& d = sink.Report(Code::LR107, import.name.span, message);
        // `lbr.LBR.Arm`: an interface; its class diagram is what is imported.
        const bool qualified = import.name.parts.size() >= 2;
        std::string owner;
        for (std::size_t i = 0; i + 1 < import.name.parts.size(); ++i) {
          if (!owner.empty()) owner += '.';
          owner += import.name.parts[i].name;
        }
        if (qualified && symbols.FindInterface(name) != nullptr) {
          d.help = "`" + name + "` is an interface; import its class diagram with `import " +
                   owner + ";`";
          d.fix = internal::ReplaceFix(import.span, "import " + owner + ";",
                                       "write `import " + owner + ";`");
        } else if (symbols.PackageExists(name)) {
          if (!symbols.ModelsInPackage(name).empty()) {
            d.help = "`" + name + "` is a package; import its models with `import " + name +
                     ".*;`";
            d.fix = internal::ReplaceFix(import.span, "import " + name + ".*;",
                                         "write `import " + name + ".*;`");
          } else {
            d.help = "`" + name + "` is a package of packages; import the models of its " +
                     "sub-packages";
          }
        } else if (std::string suggestion = qualified ? Suggest(name) : std::string();
                   !suggestion.empty()) {
          d.help = "did you mean `" + suggestion + "`?";
          d.fix = internal::RenameFix(import.name.span, name, suggestion);
        }
      } else {
        for (const ast::Import* other : singles_by_name) {
          if (other->name.parts.back().name == import.name.parts.back().name &&
              other->name.ToString() != name) {
            Diagnostic& d = sink.Report(Code::LR103, import.name.span,
                                        "`" + import.name.parts.back().name +
                                            "` is imported twice, from `" +
                                            other->name.ToString() + "` and from `" + name + "`");
            d.notes.push_back({"first imported here", other->name.span});
            d.help = "import one of them and refer to the other by its qualified name";
          }
        }
        singles_by_name.push_back(&import);
      }
    }
    imports_.push_back(state);
  }
}

std::string FileScope::Suggest(std::string_view name) const {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 4) + 1;
  for (std::string_view candidate : symbols_.AllModelNames()) {
    // Compare simple names for simple queries, qualified for qualified ones.
    std::string_view compared = candidate;
    if (name.find('.') == std::string_view::npos) {
      const auto dot = candidate.rfind('.');
      if (dot != std::string_view::npos) compared = candidate.substr(dot + 1);
    }
    // The distance is at least the lengths' difference: most names of a large library are
    // ruled out without computing it.
    const std::size_t difference =
        compared.size() > name.size() ? compared.size() - name.size() : name.size() - compared.size();
    if (difference >= best_distance) continue;
    const std::size_t distance = EditDistance(name, compared);
    if (distance < best_distance) {
      best_distance = distance;
      best = std::string(candidate);
    }
  }
  return best;
}

std::vector<FileScope::Candidate> FileScope::ModelCandidates(std::string_view simple_name) {
  // Single imports first.
  std::vector<Candidate> result;
  for (ImportState& state : imports_) {
    if (state.valid && !state.import->wildcard && state.model->name == simple_name) {
      result.push_back({state.model, &state});
    }
  }
  if (!result.empty()) return result;
  const std::string own = package_.empty() ? std::string(simple_name)
                                           : package_ + "." + std::string(simple_name);
  if (const ModelSymbol* model = symbols_.FindModel(own)) return {{model, nullptr}};
  for (ImportState& state : imports_) {
    if (!state.valid || !state.import->wildcard) continue;
    const std::string qualified = state.import->name.ToString() + "." + std::string(simple_name);
    if (const ModelSymbol* model = symbols_.FindModel(qualified)) {
      if (std::none_of(result.begin(), result.end(),
                       [&](const Candidate& c) { return c.model == model; })) {
        result.push_back({model, &state});
      }
    }
  }
  return result;
}

void FileScope::Record(const ModelSymbol* model) {
  if (model != nullptr) {
    used_models_.push_back(static_cast<std::uint32_t>(model - symbols_.models().data()));
  }
}

const ModelSymbol* FileScope::ResolveModel(const ast::QualifiedName& name, std::string_view what) {
  const ModelSymbol* model = ResolveModelUnrecorded(name, what);
  Record(model);
  return model;
}

const InterfaceSymbol* FileScope::FindInterface(const ast::QualifiedName& name) {
  const InterfaceSymbol* interface = FindInterfaceUnrecorded(name);
  if (interface != nullptr) Record(interface->diagram);
  return interface;
}

const InterfaceSymbol* FileScope::ResolveInterface(const ast::QualifiedName& name) {
  const InterfaceSymbol* interface = ResolveInterfaceUnrecorded(name);
  if (interface != nullptr) Record(interface->diagram);
  return interface;
}

const ModelSymbol* FileScope::ResolveModelUnrecorded(const ast::QualifiedName& name,
                                                     std::string_view what) {
  if (name.parts.empty()) return nullptr;
  const std::string text = name.ToString();
  if (name.parts.size() > 1) {
    if (const ModelSymbol* model = symbols_.FindModel(text)) return model;
    if (!FirstUnresolved(text)) return nullptr;
    // `screwing.Spin` is not relative to anything: qualified names are full.
    Diagnostic& d = sink_.Report(Code::LR101, name.span,
                                 "no " + std::string(what) + " `" + text +
                                     "` on the model path");
    if (std::string suggestion = Suggest(text); !suggestion.empty()) {
      d.help = "did you mean `" + suggestion + "`?";
      d.fix = internal::RenameFix(name.span, text, suggestion);
    }
    return nullptr;
  }
  std::vector<Candidate> candidates = ModelCandidates(text);
  if (candidates.size() == 1) {
    if (candidates[0].via) candidates[0].via->used = true;
    return candidates[0].model;
  }
  if (candidates.size() > 1) {
    Diagnostic& d = sink_.Report(Code::LR103, name.span,
                                 "`" + text + "` is ambiguous: " +
                                     std::to_string(candidates.size()) +
                                     " imports provide a model of that name");
    for (const Candidate& c : candidates) {
      c.via->used = true;
      d.notes.push_back({"`" + c.model->qualified_name + "` comes from this import",
                         c.via->import->span});
    }
    d.help = "write the qualified name, e.g. `" + candidates[0].model->qualified_name + "`";
    return nullptr;
  }
  if (!FirstUnresolved(text)) return nullptr;
  Diagnostic& d = sink_.Report(Code::LR101, name.span,
                               "cannot find " + std::string(what) + " `" + text +
                                   "` in package `" + (package_.empty() ? "(root)" : package_) +
                                   "` or the imports");
  if (std::string suggestion = Suggest(text); !suggestion.empty()) {
    const auto dot = suggestion.rfind('.');
    const std::string package = dot == std::string::npos ? "" : suggestion.substr(0, dot);
    if (dot != std::string::npos && suggestion.substr(dot + 1) == text) {
      d.help = "`" + suggestion + "` exists; add `import " + suggestion + ";`";
      d.fix = AddImportFix(suggestion);
    } else {
      // The simple name when it names that model here, else the qualified one (which needs no
      // import).
      const std::string simple = dot == std::string::npos ? suggestion : suggestion.substr(dot + 1);
      const std::vector<Candidate> visible = ModelCandidates(simple);
      if (visible.size() == 1 && visible[0].model->qualified_name == suggestion) {
        suggestion = simple;
      }
      d.help = "did you mean `" + suggestion + "`?";
      d.fix = internal::RenameFix(name.span, text, suggestion);
    }
  }
  return nullptr;
}

std::vector<const InterfaceSymbol*> FileScope::InterfaceCandidates(
    std::string_view simple_name, std::vector<ImportState*>& via) {
  std::vector<const InterfaceSymbol*> result;
  std::set<const ModelSymbol*> diagrams_seen;
  auto consider = [&](const ModelSymbol* diagram, ImportState* state) {
    if (diagram == nullptr || diagram->kind != ast::ModelKind::kClassDiagram) return;
    const std::string qualified = diagram->qualified_name + "." + std::string(simple_name);
    const InterfaceSymbol* found = symbols_.FindInterface(qualified);
    if (found == nullptr) return;
    if (!diagrams_seen.insert(diagram).second) {
      if (state) state->used = true;
      return;
    }
    result.push_back(found);
    via.push_back(state);
  };
  // A class diagram sees its own interfaces first.
  if (self_ && self_->kind == ast::ModelKind::kClassDiagram) {
    consider(self_, nullptr);
    if (!result.empty()) return result;
  }
  for (ImportState& state : imports_) {
    if (state.valid && !state.import->wildcard) consider(state.model, &state);
  }
  if (!result.empty()) return result;
  for (const ModelSymbol* model : symbols_.ModelsInPackage(package_)) consider(model, nullptr);
  if (!result.empty()) return result;
  for (ImportState& state : imports_) {
    if (!state.valid || !state.import->wildcard) continue;
    for (const ModelSymbol* model : symbols_.ModelsInPackage(state.import->name.ToString())) {
      consider(model, &state);
    }
  }
  return result;
}

const InterfaceSymbol* FileScope::FindInterfaceUnrecorded(const ast::QualifiedName& name) {
  if (name.parts.empty()) return nullptr;
  if (name.parts.size() == 1) {
    std::vector<ImportState*> via;
    auto candidates = InterfaceCandidates(name.parts[0].name, via);
    if (candidates.size() != 1) return nullptr;
    if (via[0]) via[0]->used = true;
    return candidates[0];
  }
  if (const InterfaceSymbol* full = symbols_.FindInterface(name.ToString())) return full;
  // `LBR.Arm`: the diagram by its visible simple name.
  if (name.parts.size() == 2) {
    std::vector<Candidate> diagrams = ModelCandidates(name.parts[0].name);
    if (diagrams.size() == 1) {
      const InterfaceSymbol* found =
          symbols_.FindInterface(diagrams[0].model->qualified_name + "." + name.parts[1].name);
      if (found && diagrams[0].via) diagrams[0].via->used = true;
      return found;
    }
  }
  return nullptr;
}

const InterfaceSymbol* FileScope::ResolveInterfaceUnrecorded(const ast::QualifiedName& name) {
  if (name.parts.empty()) return nullptr;
  if (name.parts.size() == 1) {
    std::vector<ImportState*> via;
    auto candidates = InterfaceCandidates(name.parts[0].name, via);
    if (candidates.size() == 1) {
      if (via[0]) via[0]->used = true;
      return candidates[0];
    }
    if (candidates.size() > 1) {
      Diagnostic& d = sink_.Report(Code::LR103, name.span,
                                   "`" + name.parts[0].name + "` is ambiguous: " +
                                       std::to_string(candidates.size()) +
                                       " class diagrams in scope declare an interface of that "
                                       "name");
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (via[i]) via[i]->used = true;
        d.notes.push_back({"`" + candidates[i]->qualified_name + "` is declared here",
                           candidates[i]->decl->name.span});
      }
      d.help = "write the qualified name, e.g. `" + candidates[0]->qualified_name + "`";
      return nullptr;
    }
  } else if (const InterfaceSymbol* found = FindInterface(name)) {
    return found;
  }
  if (!FirstUnresolved(name.ToString())) return nullptr;
  Diagnostic& d = sink_.Report(Code::LR101, name.span,
                               "cannot find type `" + name.ToString() + "`");
  // Suggest an interface of that name elsewhere, with the import to add (the fix only when one
  // class diagram declares it and the name is simple, so that the import is what it lacks).
  std::vector<const InterfaceSymbol*> elsewhere = InterfacesNamed(name.parts.back().name);
  if (!elsewhere.empty()) {
    const std::string& diagram = elsewhere[0]->diagram->qualified_name;
    d.help = "interface `" + name.parts.back().name + "` is declared in class diagram `" + diagram +
             "`; add `import " + diagram + ";`";
    if (elsewhere.size() == 1 && name.parts.size() == 1) d.fix = AddImportFix(diagram);
  }
  if (!d.help) {
    for (const QuantityType& q : AllQuantityTypes()) {
      if (EditDistance(q.name, name.ToString()) <= 2) {
        d.help = "did you mean the quantity type `" + std::string(q.name) + "`?";
        d.fix = internal::RenameFix(name.span, name.ToString(), std::string(q.name));
        break;
      }
    }
  }
  if (!d.help) {
    if (std::string suggestion = SuggestInterface(name.ToString()); !suggestion.empty()) {
      // A simple name that does not name the interface here is written qualified, which needs no
      // import; when several diagrams declare it, the help says so and proposes no edit.
      bool concrete = true;
      if (suggestion.find('.') == std::string::npos && !VisibleInterface(suggestion)) {
        const std::vector<const InterfaceSymbol*> named = InterfacesNamed(suggestion);
        if (named.size() == 1) {
          suggestion = named[0]->qualified_name;
        } else {
          concrete = false;
        }
      }
      if (concrete) {
        d.help = "did you mean `" + suggestion + "`?";
        d.fix = internal::RenameFix(name.span, name.ToString(), suggestion);
      } else {
        d.help = "did you mean `" + suggestion + "`? Several class diagrams declare it; " +
                 "import the one you mean";
      }
    }
  }
  return nullptr;
}

std::string FileScope::SuggestInterface(std::string_view name) const {
  // Interfaces visible here by their simple name first (`Manipulator`), then every interface by
  // its qualified name (with the import it needs).
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 4) + 1;
  const bool qualified = name.find('.') != std::string_view::npos;
  for (const ModelSymbol& model : symbols_.models()) {
    if (model.kind != ast::ModelKind::kClassDiagram) continue;
    for (const InterfaceSymbol* interface : symbols_.InterfacesOf(model)) {
      const std::string& simple = interface->decl->name.name;
      const std::size_t distance =
          EditDistance(name, qualified ? std::string_view(interface->qualified_name) : simple);
      if (distance < best_distance) {
        best_distance = distance;
        best = qualified ? interface->qualified_name : simple;
      }
    }
  }
  return best;
}

void FileScope::ReportUnusedImports() {
  for (const ImportState& state : imports_) {
    if (!state.valid || state.used) continue;
    Diagnostic& d = sink_.Report(
        Code::LR108, state.import->span,
        "import `" + state.import->name.ToString() + (state.import->wildcard ? ".*" : "") +
            "` is never used");
    d.help = "remove the import";
    if (!text_.empty()) {
      d.fix = internal::RemoveItem(text_, state.import->span,
                                   "remove the import of `" + state.import->name.ToString() +
                                       (state.import->wildcard ? ".*" : "") + "`");
    }
  }
}

std::vector<const InterfaceSymbol*> FileScope::InterfacesNamed(std::string_view simple) const {
  std::vector<const InterfaceSymbol*> result;
  for (const ModelSymbol& model : symbols_.models()) {
    if (model.kind != ast::ModelKind::kClassDiagram) continue;
    if (const InterfaceSymbol* found =
            symbols_.FindInterface(model.qualified_name + "." + std::string(simple))) {
      result.push_back(found);
    }
  }
  return result;
}

bool FileScope::VisibleInterface(std::string_view simple) {
  // A look-up, not a use: the imports it goes through stay as they were (LR108).
  std::vector<bool> used;
  for (const ImportState& state : imports_) used.push_back(state.used);
  std::vector<ImportState*> via;
  const bool visible = InterfaceCandidates(simple, via).size() == 1;
  for (std::size_t i = 0; i < imports_.size(); ++i) imports_[i].used = used[i];
  return visible;
}

std::optional<Fix> FileScope::AddImportFix(const std::string& name) const {
  if (text_.empty()) return std::nullopt;
  const std::string line = "import " + name + ";";
  const std::string title = "add `" + line + "`";
  const FileId file = file_.file;
  if (!file_.imports.empty()) {
    const Span last = file_.imports.back().span;
    return internal::InsertLineAfter(file, text_, last.end, last.begin, line, title);
  }
  if (file_.package) {
    // After the package line, separated from it as the model is (by a blank line, usually).
    const Span package = file_.package_span;
    Fix fix = internal::InsertLineAfter(file, text_, package.end, package.begin, line, title);
    const std::uint32_t next = internal::edit_detail::PastNewline(text_, fix.span.begin);
    if (fix.replacement.front() != ' ' && internal::edit_detail::BlankLine(text_, next)) {
      fix.replacement.insert(0, internal::edit_detail::Newline(text_));
    }
    return fix;
  }
  return Fix{Span{file, 0, 0},
             line + std::string(internal::edit_detail::Newline(text_)) +
                 std::string(internal::edit_detail::Newline(text_)),
             title};
}

}  // namespace lr
