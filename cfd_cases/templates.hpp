#pragma once
// Case templates: files under cfd_cases/templates/ with @name@ placeholders.
// A case is common/ overlaid by the model's folder, every placeholder filled.

#include <filesystem>
#include <map>
#include <string>

namespace diefill::cfd {

using Variables = std::map<std::string, std::string>;

// Where the templates are: $DIEFILL_CFD_TEMPLATES if set; else
// <binary>/../share/diefill/cfd_templates when installed; else the source
// tree's cfd_cases/templates (compiled in). Throws when none exists.
std::filesystem::path templates_dir();

// Replaces every @name@ in `text`; an unknown name is an error (a template and
// the code that fills it must agree), naming `origin` in the message.
std::string render(const std::string& text, const Variables& variables, const std::string& origin);

// Renders every file of templates_dir()/common and templates_dir()/model into
// `case_dir` (the model's file wins where both have one). Returns the count.
int render_templates(const std::string& model, const std::filesystem::path& case_dir, const Variables& variables);

}  // namespace diefill::cfd
