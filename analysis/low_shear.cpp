#include "analysis/low_shear.hpp"

#include <cmath>
#include <map>
#include <utility>

namespace granular::analysis {
namespace {

Estimate mean_over(const std::vector<Estimate>& v) {
  const double n = double(v.size());
  double m = 0;
  for (const auto& e : v) m += e.value;
  m /= n;
  if (v.size() < 2) return {m, v.front().error};
  double ss = 0;
  for (const auto& e : v) ss += (e.value - m) * (e.value - m);
  return {m, std::sqrt(ss / (n - 1) / n)};
}

// (mu, phi) to 1e-9: the methods' files state phi each in their own way (0.8 typed in a
// config, 0.795 + 0.005 computed by a plan), and the three must meet at one (mu, phi).
std::pair<double, double> key_of(double mu, double phi) {
  return {std::round(mu * 1e9) / 1e9, std::round(phi * 1e9) / 1e9};
}

}  // namespace

std::vector<LowShearLimit> low_shear_limits(const std::vector<StatePoint>& points, const std::vector<QsSample>& qs) {
  std::map<std::pair<double, double>, LowShearLimit> byKey;
  std::map<std::pair<double, double>, std::vector<const StatePoint*>> sc;
  for (const auto& p : points) {
    auto& L = byKey[key_of(p.mu, p.phi)];
    L.mu = key_of(p.mu, p.phi).first, L.phi = key_of(p.mu, p.phi).second;
    if (p.method == Method::sllod) {
      if (!L.SL || p.rate < L.SL->rate) L.SL = MethodLimit{p.S, p.P, p.rate, 0};
      L.SL->runs += 1;
    } else if (p.method == Method::stress) {
      sc[key_of(p.mu, p.phi)].push_back(&p);
    }
  }
  for (const auto& [key, list] : sc) {
    std::vector<Estimate> S, P;
    double rate = 0;
    for (const auto* p : list) S.push_back(p->S), P.push_back(p->P), rate += p->rate / double(list.size());
    byKey[key].SC = MethodLimit{mean_over(S), mean_over(P), rate, int(list.size())};
  }
  std::map<std::pair<double, double>, std::vector<const QsSample*>> qsBy;
  for (const auto& s : qs) qsBy[key_of(s.mu, s.phi)].push_back(&s);
  for (const auto& [key, list] : qsBy) {
    std::vector<Estimate> S, P;
    for (const auto* s : list) S.push_back(s->S), P.push_back(s->P);
    auto& L = byKey[key];
    L.mu = key.first, L.phi = key.second;
    L.QS = MethodLimit{mean_over(S), mean_over(P), 0.0, int(list.size())};
  }
  std::vector<LowShearLimit> out;
  for (auto& [k, L] : byKey)
    if (L.SL || L.QS || L.SC) out.push_back(L);
  return out;
}

std::vector<MacroscopicFriction> macroscopic_friction(const std::vector<FlowCurve>& curves) {
  std::vector<MacroscopicFriction> out;
  for (const auto& c : curves) {
    if (c.points.empty()) continue;
    const auto& p = c.points.front();
    if (!(p.P.value > 0)) continue;
    const double r = p.S.value / p.P.value;
    const double rel = std::hypot(p.S.value != 0 ? p.S.error / p.S.value : 0.0, p.P.error / p.P.value);
    out.push_back({c.mu, c.phi, p.rate, c.branch, {r, std::abs(r) * rel}});
  }
  return out;
}

std::vector<FrictionLevel> friction_levels(const std::vector<MacroscopicFriction>& values) {
  std::map<std::pair<double, int>, std::vector<const MacroscopicFriction*>> groups;
  for (const auto& v : values)
    if (v.ratio.error > 0) groups[{v.mu, int(v.branch)}].push_back(&v);
  std::vector<FrictionLevel> out;
  for (const auto& [key, list] : groups) {
    double sw = 0, swx = 0;
    for (const auto* v : list) {
      const double w = 1.0 / (v->ratio.error * v->ratio.error);
      sw += w, swx += w * v->ratio.value;
    }
    FrictionLevel l;
    l.mu = key.first, l.branch = list.front()->branch, l.points = int(list.size());
    l.mean = {swx / sw, 1.0 / std::sqrt(sw)};
    for (const auto* v : list) {
      const double r = (v->ratio.value - l.mean.value) / v->ratio.error;
      l.constancy.chi2 += r * r;
    }
    l.constancy.ndf = l.points - 1;
    out.push_back(l);
  }
  return out;
}

}  // namespace granular::analysis
