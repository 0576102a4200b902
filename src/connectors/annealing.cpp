#include "annealing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <unordered_map>

namespace chopper {

using vdbops::Vec3;

double coverage_radius(double connector_radius, double component_area) {
  return std::min(20 * connector_radius, 0.5 * std::sqrt(std::max(0.0, component_area)));
}

double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = vdbops::dot(d1, d1), e = vdbops::dot(d2, d2), f = vdbops::dot(d2, r);
  double s = 0, t = 0;
  if (a <= 1e-18 && e <= 1e-18) return vdbops::norm(r);
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = vdbops::dot(d1, r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = vdbops::dot(d1, d2), den = a * e - b * b;
      s = den > 1e-18 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return vdbops::norm((p0 + d1 * s) - (q0 + d2 * t));
}

bool sites_interfere(const AnnealSite& x, const AnnealSite& y) {
  const double need = x.radius + y.radius;
  if (vdbops::norm(x.position - y.position) >
      need + vdbops::norm(x.b - x.a) + vdbops::norm(y.b - y.a))
    return false;
  return segment_distance(x.a, x.b, y.a, y.b) < need;
}

namespace {

/// Coverage two connectors of one component share: 2π (r_C − d/2)² when d < 2 r_C.
double overlap(const AnnealSite& x, const AnnealSite& y, double rc) {
  const double d = vdbops::norm(x.position - y.position);
  return d < 2 * rc ? 2 * M_PI * (rc - 0.5 * d) * (rc - 0.5 * d) : 0.0;
}

/// C_i / (ε + covered) with the coverage counted up to the component's area: beyond full
/// coverage another connector gains nothing (in eq. 10 as printed it always gains, so large
/// sections filled up with a dozen pegs).
double component_term(double area, double covered, double eps) {
  double e = area / (eps + std::clamp(covered, 0.0, area));
  if (covered < 0) e += -covered / area;
  return e;
}

/// The annealer's state with incremental updates of eq. 10.
class State {
 public:
  State(const AnnealProblem& p, const AnnealParams& params)
      : p_(p),
        eps_(params.epsilon),
        wi_(params.w_interference),
        cost_(params.connector_cost),
        present_(p.sites.size(), 0),
        where_(p.sites.size(), -1),
        covered_(p.component_area.size(), 0.0),
        term_(p.component_area.size(), 0.0),
        members_(p.component_area.size()) {
    for (size_t i = 0; i < term_.size(); ++i) {
      term_[i] = component_term(p.component_area[i], 0, eps_);
      sum_terms_ += term_[i];
    }
    set_up_cells();
  }
  double energy() const { return wi_ * interfering_ + sum_terms_ + cost_ * double(all_.size()); }
  bool present(int k) const { return present_[k]; }
  size_t count() const { return all_.size(); }
  int chosen_at(size_t i) const { return all_[i]; }
  int interfering() const { return interfering_; }

  void toggle(int k) {
    const AnnealSite& s = p_.sites[k];
    const int g = s.component;
    const double rc = p_.coverage_radius[g];
    double d_cov = M_PI * rc * rc;
    for (int l : members_[g])
      if (l != k) d_cov -= overlap(s, p_.sites[l], rc);
    const int d_int = interfering_with(k);
    const auto c = cell_of(s.position);
    std::vector<int>& in_cell = chosen_cells_[cell_key(c[0], c[1], c[2])];
    if (present_[k]) {
      remove_from(members_[g], k);
      remove_from(in_cell, k);
      remove_all(k);
      covered_[g] -= d_cov;
      interfering_ -= d_int;
    } else {
      members_[g].push_back(k);
      in_cell.push_back(k);
      where_[k] = int(all_.size());
      all_.push_back(k);
      covered_[g] += d_cov;
      interfering_ += d_int;
    }
    present_[k] ^= 1;
    sum_terms_ -= term_[g];
    term_[g] = component_term(p_.component_area[g], covered_[g], eps_);
    sum_terms_ += term_[g];
  }

 private:
  static void remove_from(std::vector<int>& v, int k) {
    auto it = std::find(v.begin(), v.end(), k);
    *it = v.back();
    v.pop_back();
  }
  /// Chosen sites are kept in a hash grid whose cells are as wide as two interfering sites can
  /// be apart (a model with a hundred cuts has hundreds of thousands of sites and hundreds of
  /// chosen ones): a toggle looks at the chosen sites in the 27 cells around it only.
  void set_up_cells() {
    double reach = 1e-9;
    for (const AnnealSite& x : p_.sites)
      reach = std::max(reach, x.radius + vdbops::norm(x.b - x.a));
    cell_ = 2 * reach;
  }
  std::array<int, 3> cell_of(const Vec3& p) const {
    return {int(std::floor(p.x / cell_)), int(std::floor(p.y / cell_)),
            int(std::floor(p.z / cell_))};
  }
  static uint64_t cell_key(int i, int j, int k) {
    return (uint64_t(uint32_t(i)) << 42) ^ (uint64_t(uint32_t(j) & 0x1fffff) << 21) ^
           (uint64_t(uint32_t(k)) & 0x1fffff);
  }
  int interfering_with(int k) const {
    const AnnealSite& s = p_.sites[k];
    const auto c = cell_of(s.position);
    int n = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = chosen_cells_.find(cell_key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == chosen_cells_.end()) continue;
          for (int l : it->second) n += l != k && sites_interfere(s, p_.sites[l]);
        }
    return n;
  }
  void remove_all(int k) {
    const int i = where_[k];
    all_[i] = all_.back();
    where_[all_[i]] = i;
    all_.pop_back();
    where_[k] = -1;
  }

  const AnnealProblem& p_;
  double eps_, wi_, cost_;
  std::vector<char> present_;
  std::vector<int> where_, all_;
  std::vector<double> covered_, term_;
  std::vector<std::vector<int>> members_;
  double cell_ = 1;
  std::unordered_map<uint64_t, std::vector<int>> chosen_cells_;  // cell → chosen sites in it
  double sum_terms_ = 0;
  int interfering_ = 0;
};

}  // namespace

double placement_energy(const AnnealProblem& problem, const std::vector<int>& chosen,
                        const AnnealParams& params) {
  State s(problem, params);
  for (int k : chosen) s.toggle(k);
  return s.energy();
}

AnnealResult anneal_connectors(const AnnealProblem& problem, const AnnealParams& params) {
  AnnealResult out;
  const size_t n = problem.sites.size();
  State s(problem, params);
  if (n == 0) {
    out.energy = s.energy();
    return out;
  }
  // Portable draws (std distributions differ between standard libraries).
  std::mt19937_64 rng(params.seed);
  auto below = [&](size_t m) { return size_t(rng() % m); };
  auto unit = [&] { return double(rng() >> 11) * (1.0 / 9007199254740992.0); };

  std::vector<int> best;
  double best_e = s.energy();
  auto remember = [&] {
    if (s.energy() < best_e - 1e-12 * std::abs(best_e)) {
      best_e = s.energy();
      best.assign(size_t(s.count()), 0);
      for (size_t i = 0; i < s.count(); ++i) best[i] = s.chosen_at(i);
    }
  };
  // One mutation; returns the undo (one or two toggles) so a rejected move can be reverted.
  auto mutate = [&](int undo[2]) {
    undo[0] = undo[1] = -1;
    if (s.count() == 0 || rng() % 2 == 0) {
      undo[0] = int(below(n));
      s.toggle(undo[0]);
      return;
    }
    const int out_k = s.chosen_at(below(s.count()));
    int in_k = int(below(n));
    for (int tries = 0; s.present(in_k) && tries < 8; ++tries) in_k = int(below(n));
    if (s.present(in_k)) {
      undo[0] = out_k;
      s.toggle(out_k);
      return;
    }
    s.toggle(out_k);
    s.toggle(in_k);
    undo[0] = in_k;
    undo[1] = out_k;
  };
  auto step = [&](double temperature) {
    const double e0 = s.energy();
    int undo[2];
    mutate(undo);
    const double e1 = s.energy();
    const bool accept =
        e1 <= e0 || (temperature > 0 && unit() < std::exp(-(e1 - e0) / temperature));
    if (!accept) {
      for (int k : undo)
        if (k >= 0) s.toggle(k);
    } else {
      remember();
    }
  };
  for (int it = 0; it < params.init_iterations; ++it) step(0.0);
  // Start hot enough to move a connector across a component: a tenth of the mean term.
  const double t0 =
      0.1 * std::max(1e-9, (s.energy() - params.w_interference * s.interfering()) /
                               double(std::max<size_t>(1, problem.component_area.size())));
  for (int it = 0; it < params.iterations; ++it) step(t0 * (1.0 - double(it) / params.iterations));
  std::sort(best.begin(), best.end());
  out.chosen = best;
  out.energy = best_e;
  State check(problem, params);
  for (int k : best) check.toggle(k);
  out.interfering_pairs = check.interfering();
  return out;
}

std::vector<int> cover_bare_components(const AnnealProblem& problem, std::vector<int> chosen) {
  const size_t groups = problem.component_area.size();
  std::vector<int> count(groups, 0);
  std::vector<std::vector<int>> sites_of(groups);
  for (int k = 0; k < int(problem.sites.size()); ++k)
    sites_of[size_t(problem.sites[size_t(k)].component)].push_back(k);
  std::vector<char> on(problem.sites.size(), 0);
  for (int k : chosen) {
    on[size_t(k)] = 1;
    ++count[size_t(problem.sites[size_t(k)].component)];
  }
  for (size_t g = 0; g < groups; ++g) {
    if (count[g] > 0 || sites_of[g].empty()) continue;
    // A site clear of everything chosen but @p out (the sites about to go) and of @p with.
    auto clear = [&](int k, const std::vector<int>& out, int with) {
      if (with >= 0 && sites_interfere(problem.sites[size_t(k)], problem.sites[size_t(with)]))
        return false;
      for (size_t l = 0; l < on.size(); ++l)
        if (on[l] && std::find(out.begin(), out.end(), int(l)) == out.end() &&
            sites_interfere(problem.sites[size_t(k)], problem.sites[l]))
          return false;
      return true;
    };
    // The site with the fewest conflicts whose conflicts can all go: dropped where their
    // component keeps another connector, else moved to another of its sites clear of the rest.
    int best = -1;
    std::vector<int> best_drop, best_add;
    for (int k : sites_of[g]) {
      std::vector<int> drop, add;
      std::map<int, int> taken;  // component → its conflicting sites
      for (size_t l = 0; l < on.size(); ++l)
        if (on[l] && sites_interfere(problem.sites[size_t(k)], problem.sites[l])) {
          drop.push_back(int(l));
          ++taken[problem.sites[l].component];
        }
      bool possible = true;
      for (const auto& [c, n] : taken) {
        if (count[size_t(c)] > n) continue;
        int moved = -1;
        for (int r : sites_of[size_t(c)])
          if (!on[size_t(r)] && clear(r, drop, k)) {
            moved = r;
            break;
          }
        if (moved < 0) {
          possible = false;
          break;
        }
        add.push_back(moved);
      }
      if (possible && (best < 0 || drop.size() + add.size() < best_drop.size() + best_add.size())) {
        best = k;
        best_drop = drop;
        best_add = add;
        if (drop.empty()) break;
      }
    }
    if (best < 0) continue;
    for (int l : best_drop) {
      on[size_t(l)] = 0;
      --count[size_t(problem.sites[size_t(l)].component)];
    }
    for (int r : best_add) {
      on[size_t(r)] = 1;
      ++count[size_t(problem.sites[size_t(r)].component)];
    }
    on[size_t(best)] = 1;
    ++count[g];
  }
  std::vector<int> out;
  for (size_t k = 0; k < on.size(); ++k)
    if (on[k]) out.push_back(int(k));
  return out;
}

}  // namespace chopper
