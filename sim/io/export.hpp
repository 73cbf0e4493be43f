// One frame of an H5MD file as text for other tools: a LAMMPS data file (atom_style sphere,
// the Lees-Edwards offset as the xy tilt of a triclinic box) or extended XYZ for OVITO/ASE.
#pragma once
#include <string>

namespace granular::h5md {
enum class ExportFormat { lammps_data, extxyz };
// frame < 0 counts from the end. Throws h5::Error or std::runtime_error.
void export_frame(const std::string& h5_path, long frame, ExportFormat format, const std::string& out_path);
}  // namespace granular::h5md
