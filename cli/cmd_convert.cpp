// `soilunit convert FILE.json --dialect lammps [--out NEW.json]`: a lab
// config or calibration target in the report's law rewritten in LAMMPS's
// (calibrator/dialect_conversion_of_target.hpp).
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/error.hpp"
#include "dialect_conversion_of_target.hpp"
#include "io/json_reader.hpp"
#include "io/output.hpp"

namespace soilunit {

void register_convert_command(CLI::App& app) {
  struct Args {
    std::string file, dialect = "lammps", out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("convert", "Rewrite a lab config or target from the report's law in an engine's dialect");
  c->add_option("file", a->file, "lab config or target (JSON)")->required();
  c->add_option("--dialect", a->dialect, "the engine's law")->check(CLI::IsMember({"lammps"}))->capture_default_str();
  c->add_option("--out", a->out, "output file (default: standard output)");
  c->callback([a]() {
    const nlohmann::json doc = config::parse_strict(config::read_input_file(a->file, "file"), a->file);
    const std::string text = calibrator::lammps_dialect_of(doc, a->file).dump(2) + "\n";
    if (a->out.empty()) {
      std::cout << text;
      return;
    }
    AtomicFile file(a->out);
    file.stream() << text;
    file.commit();
  });
}

}  // namespace soilunit
