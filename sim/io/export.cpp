#include "export.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "h5md.hpp"

namespace granular::h5md {

void export_frame(const std::string& h5_path, long k, ExportFormat format, const std::string& out_path) {
  Reader r(h5_path);
  const Frame f = r.frame(k);
  const auto& sp = r.particles();
  const double L = r.box_length();
  // Tilt in [-L/2, L/2): the image above is shifted by the offset, equivalently by offset - L.
  double tilt = f.lees_edwards_offset;
  if (tilt >= 0.5 * L) tilt -= L;
  std::ofstream out(out_path);
  if (!out) throw std::runtime_error(out_path + ": cannot write");
  out << std::setprecision(17);
  const std::size_t n = sp.size();
  if (format == ExportFormat::lammps_data) {
    out << "LAMMPS data file from granular: " << h5_path << " frame step " << f.step << " strain " << f.strain
        << "\n\n";
    out << n << " atoms\n4 atom types\n\n";
    out << 0.0 << " " << L << " xlo xhi\n" << 0.0 << " " << L << " ylo yhi\n" << -0.5 << " " << 0.5
        << " zlo zhi\n" << tilt << " 0 0 xy xz yz\n\n";
    out << "Atoms # sphere\n\n";
    for (std::size_t i = 0; i < n; ++i) {
      const double d = sp.diameter[i];
      // 2D LAMMPS: density is mass per area of the disk.
      const double density = sp.mass[i] / (M_PI * 0.25 * d * d);
      double x = f.position[2 * i], y = f.position[2 * i + 1];
      // Into the triclinic cell: at height y it spans [tilt y/L, L + tilt y/L).
      const double lo = tilt * y / L;
      x -= L * std::floor((x - lo) / L);
      out << sp.id[i] + 1 << " " << sp.species[i] + 1 << " " << d << " " << density << " " << x << " " << y
          << " 0\n";
    }
    out << "\nVelocities\n\n";
    for (std::size_t i = 0; i < n; ++i)
      out << sp.id[i] + 1 << " " << f.velocity[2 * i] << " " << f.velocity[2 * i + 1] << " 0 0 0 "
          << f.angular_velocity[i] << "\n";
  } else {
    out << n << "\n";
    out << "Lattice=\"" << L << " 0 0 " << tilt << " " << L << " 0 0 0 1\" "
        << "Properties=species:S:1:pos:R:3:velo:R:3:diameter:R:1:omega:R:1:id:I:1:type:I:1 "
        << "Time=" << f.time << " strain=" << f.strain << " shear_rate=" << f.shear_rate << " pbc=\"T T F\"\n";
    // Species k is written as element k+1 (H, He, Li, Be) so that ASE accepts it; `type` is k.
    static const char* kElement[] = {"H", "He", "Li", "Be"};
    for (std::size_t i = 0; i < n; ++i)
      out << kElement[sp.species[i] & 3] << " " << f.position[2 * i] << " " << f.position[2 * i + 1] << " 0 "
          << f.velocity[2 * i] << " " << f.velocity[2 * i + 1] << " 0 " << sp.diameter[i] << " "
          << f.angular_velocity[i] << " " << sp.id[i] << " " << sp.species[i] << "\n";
  }
  if (!out) throw std::runtime_error(out_path + ": write failed (disk full?)");
}

}  // namespace granular::h5md
