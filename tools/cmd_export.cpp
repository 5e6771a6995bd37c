// breccia export FILE --csv DIR: a state (checkpoint, or the last checkpoint of
// a record) as CSV tables.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "app/export_csv.hpp"
#include "app/export_vtk.hpp"
#include "format/record.hpp"

namespace breccia::cli {

void add_export(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("export", "export a state as CSV tables or VTK (ParaView) files");
  struct Opts {
    std::string file, csv, vtk;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("file", o->file, "checkpoint or run record")->required()->check(CLI::ExistingFile);
  cmd->add_option("--csv", o->csv, "folder for bodies.csv, contacts.csv, wall_contacts.csv, bonds.csv, breaks.csv");
  cmd->add_option("--vtk", o->vtk, "folder for ParaView .vtp files and series.pvd (a record: each checkpoint in it)");
  cmd->callback([o, &exit_code] {
    if (o->csv.empty() && o->vtk.empty())
      throw CLI::ValidationError("export", "nothing to export: give --csv DIR or --vtk DIR");
    if (!o->csv.empty()) {
      const LoadedCheckpoint c = load_any_state(o->file);
      for (const std::string& f : export_csv(c.world, o->csv)) std::printf("wrote %s\n", f.c_str());
    }
    if (!o->vtk.empty())  // export_vtk.hpp: every checkpoint of a record, and series.pvd
      for (const VtkFiles& f : export_vtk_series({o->file}, o->vtk))
        std::printf("wrote %s, %s, %s, %s, %s\n", f.bodies.c_str(), f.contacts.c_str(), f.bonds.c_str(),
                    f.walls.c_str(), f.centroids.c_str());
    exit_code = 0;
  });
}

}  // namespace breccia::cli
