// granular export FILE.h5 [--frame K] --format lammps-data|extxyz -o OUT
#include <fmt/format.h>

#include "commands.hpp"
#include "export.hpp"

void register_export(CLI::App& app) {
  struct Args {
    std::string input, format, output;
    long frame = -1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("export", "write one frame for LAMMPS (read_data) or OVITO/ASE (extended XYZ)");
  c->add_option("file", a->input, "H5MD file")->required()->check(CLI::ExistingFile);
  c->add_option("--frame", a->frame, "frame index (negative counts from the end; default: last)");
  c->add_option("--format", a->format, "lammps-data or extxyz")->required()->check(CLI::IsMember({"lammps-data", "extxyz"}));
  c->add_option("-o,--output", a->output, "output file")->required();
  c->callback([a] {
    granular::cli::g_action = [a]() -> int {
      granular::h5md::export_frame(a->input, a->frame,
                                   a->format == "extxyz" ? granular::h5md::ExportFormat::extxyz
                                                         : granular::h5md::ExportFormat::lammps_data,
                                   a->output);
      fmt::print("granular: wrote {}\n", a->output);
      return 0;
    };
  });
}
