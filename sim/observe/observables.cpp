#include "sim/observe/observables.hpp"

namespace granular {

std::vector<bool> find_rattlers(std::size_t n, const std::vector<std::int32_t>& pairs, int z_min) {
  std::vector<int> z(n, 0);
  for (auto v : pairs) ++z[static_cast<std::size_t>(v)];
  // Adjacency in CSR form so removals can update the neighbours' counts.
  std::vector<std::int32_t> start(n + 1, 0), adj(pairs.size());
  for (auto v : pairs) ++start[static_cast<std::size_t>(v) + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t c = 0; c + 1 < pairs.size(); c += 2) {
    const auto a = static_cast<std::size_t>(pairs[c]), b = static_cast<std::size_t>(pairs[c + 1]);
    adj[static_cast<std::size_t>(fill[a]++)] = static_cast<std::int32_t>(b);
    adj[static_cast<std::size_t>(fill[b]++)] = static_cast<std::int32_t>(a);
  }
  std::vector<bool> rattler(n, false);
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < n; ++i)
    if (z[i] < z_min) {
      rattler[i] = true;
      queue.push_back(i);
    }
  while (!queue.empty()) {
    const std::size_t i = queue.back();
    queue.pop_back();
    for (auto k = start[i]; k < start[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(adj[static_cast<std::size_t>(k)]);
      if (rattler[j]) continue;
      if (--z[j] < z_min) {
        rattler[j] = true;
        queue.push_back(j);
      }
    }
  }
  return rattler;
}

Observables measure(const Simulation& sim) {
  const Particles& p = sim.particles();
  const ContactSums& s = sim.last_sums();
  const double V = sim.box().area();
  const std::size_t n = p.size();
  Observables o;
  o.shear_stress = -s.virial_xy / V;
  o.pressure = (s.virial_xx + s.virial_yy) / (2.0 * V);
  double pxpy = 0, p2 = 0, rot = 0;
  for (std::size_t i = 0; i < n; ++i) {
    pxpy += p.ux[i] * p.uy[i];
    p2 += p.ux[i] * p.ux[i] + p.uy[i] * p.uy[i];
    rot += p.omega[i] * p.omega[i] / p.inv_inertia[i];
  }
  o.kinetic_shear_stress = -p.mass * pxpy / V;
  o.kinetic_pressure = p.mass * p2 / (2.0 * V);
  o.temperature = n ? p.mass * p2 / (2.0 * double(n)) : 0.0;
  o.kinetic_energy = 0.5 * p.mass * p2;
  o.rotational_energy = 0.5 * rot;
  o.elastic_energy = s.elastic_energy;
  o.tangential_energy = s.tangential_energy;
  o.contacts = s.contacts;
  o.coordination_number = n ? 2.0 * double(s.contacts) / double(n) : 0.0;
  const int z_min = sim.params().contact.mu > 0 ? 2 : 3;
  const auto& pairs = sim.pair_forces().contact_pairs();
  const auto rattler = find_rattlers(n, pairs, z_min);
  std::size_t kept = 0, kept_contacts = 0;
  for (std::size_t i = 0; i < n; ++i) kept += rattler[i] ? 0 : 1;
  for (std::size_t c = 0; c + 1 < pairs.size(); c += 2)
    if (!rattler[static_cast<std::size_t>(pairs[c])] && !rattler[static_cast<std::size_t>(pairs[c + 1])]) ++kept_contacts;
  o.coordination_number_nonrattler = kept ? 2.0 * double(kept_contacts) / double(kept) : 0.0;
  return o;
}

}  // namespace granular
