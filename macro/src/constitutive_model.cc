#include "cosmic/macro/constitutive_model.h"

#include <cctype>
#include <deal.II/base/exceptions.h>

namespace cosmic::macro {

std::map<std::string, ModelFactory::Entry>& ModelFactory::registry() {
  // A function-local static avoids the static-initialisation-order problem: models register
  // themselves from static initialisers in other translation units.
  static std::map<std::string, Entry> models;
  return models;
}

bool ModelFactory::add(const std::string& name, const std::string& description, Creator create,
                       Declarer declare) {
  auto [it, inserted] = registry().emplace(name, Entry{description, create, declare});
  if (!inserted)
    throw std::logic_error("constitutive model '" + name + "' registered twice");
  return true;
}

std::string ModelFactory::pattern_names() {
  std::string names;
  for (const auto& [name, entry] : registry())
    names += (names.empty() ? "" : "|") + name;
  return names;
}

std::string ModelFactory::subsection_name(const std::string& name) {
  std::string s = name;
  if (!s.empty())
    s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

void ModelFactory::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Material model");
  {
    std::string doc = "Constitutive model at every quadrature point. Available:";
    for (const auto& [name, entry] : registry())
      doc += "\n  '" + name + "': " + entry.description;
    const std::string default_name =
        registry().count("linear cosserat") ? "linear cosserat" : registry().begin()->first;
    prm.declare_entry("Model", default_name, dealii::Patterns::Selection(pattern_names()), doc);
    for (const auto& [name, entry] : registry()) {
      prm.enter_subsection(subsection_name(name));
      entry.declare(prm);
      prm.leave_subsection();
    }
  }
  prm.leave_subsection();
}

std::unique_ptr<ConstitutiveModel> ModelFactory::create(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Material model");
  const std::string name = prm.get("Model");
  auto it = registry().find(name);
  if (it == registry().end()) {
    prm.leave_subsection();
    throw std::invalid_argument("unknown constitutive model '" + name +
                                "' (available: " + pattern_names() + ")");
  }
  auto model = it->second.create();
  prm.enter_subsection(subsection_name(name));
  model->parse_parameters(prm);
  prm.leave_subsection();
  prm.leave_subsection();
  return model;
}

std::unique_ptr<ConstitutiveModel> ModelFactory::create_default(const std::string& name) {
  dealii::ParameterHandler prm;
  declare_parameters(prm);
  prm.enter_subsection("Material model");
  prm.set("Model", name);
  prm.leave_subsection();
  return create(prm);
}

} // namespace cosmic::macro
