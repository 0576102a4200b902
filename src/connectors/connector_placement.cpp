#include "connector_placement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "connector_shapes.h"
#include "joint_capacity.h"
#include "src/search/grid_components.h"
#include "src/search/obb.h"

namespace chopper {

using vdbops::Vec3;

namespace {

/// Distance to the nearest of the leaf's bounds other than @p skip (≤ 0 inside).
double other_bounds(const Part& leaf, const vdbops::Plane& skip, const Vec3& p) {
  double d = -1e300;
  for (const auto& hs : leaf.bounds)
    if (hs.plane != skip) d = std::max(d, hs.distance(p));
  return d;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

/// One cut's cross-section on a pixel lattice of the plane.
struct Section {
  Vec3 origin, u, v;
  int nu = 0, nv = 0;
  double pixel = 0;
  std::vector<int> owner;  ///< per pixel: index of (negative leaf, positive leaf) pair, −1 outside
  std::vector<std::pair<int, int>> pairs;  ///< leaf indices into tree.leaves
  Vec3 at(int i, int j) const { return origin + u * (i * pixel) + v * (j * pixel); }
};

Section sample_section(const PlacementInput& in, int cut_index, double pixel) {
  Section s;
  s.pixel = pixel;
  const auto& leaves = in.tree.leaves;
  const Cut& cut = in.tree.cuts[cut_index];
  std::vector<int> neg, pos;  // the leaves under this cut (not another one on its plane)
  for (int k = 0; k < int(leaves.size()); ++k)
    if (in.tree.cut_above(leaves[k]->id, cut.plane) == cut_index)
      for (const auto& hs : leaves[k]->bounds)
        if (hs.plane == cut.plane) (hs.side > 0 ? neg : pos).push_back(k);
  const Frame f = frame_on_normal(cut.plane.normal);
  s.u = f.axis[1];
  s.v = f.axis[2];
  const double h = in.solid.voxel_size();
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (const auto* side : {&neg, &pos})
    for (int k : *side)
      for (uint32_t i : leaves[k]->interior) {
        const Vec3 p = in.samples.interior[i].d();
        if (std::abs(cut.plane.signed_distance(p)) > h) continue;
        u0 = std::min(u0, vdbops::dot(s.u, p));
        u1 = std::max(u1, vdbops::dot(s.u, p));
        v0 = std::min(v0, vdbops::dot(s.v, p));
        v1 = std::max(v1, vdbops::dot(s.v, p));
      }
  if (u0 > u1) return s;
  u0 -= 2 * h;
  v0 -= 2 * h;
  s.nu = int((u1 + 2 * h - u0) / pixel) + 1;
  s.nv = int((v1 + 2 * h - v0) / pixel) + 1;
  s.origin = cut.plane.normal * cut.plane.offset + s.u * u0 + s.v * v0;
  std::vector<Vec3> pts(size_t(s.nu) * s.nv);
  for (int j = 0; j < s.nv; ++j)
    for (int i = 0; i < s.nu; ++i) pts[size_t(j) * s.nu + i] = s.at(i, j);
  const std::vector<double> phi = in.solid.sample(pts);
  s.owner.assign(pts.size(), -1);
  std::map<std::pair<int, int>, int> pair_index;
  for (size_t p = 0; p < pts.size(); ++p) {
    if (phi[p] >= 0) continue;
    int a = -1, b = -1;
    for (int k : neg)
      if (other_bounds(*leaves[k], cut.plane, pts[p]) <= 0) {
        a = k;
        break;
      }
    for (int k : pos)
      if (other_bounds(*leaves[k], cut.plane, pts[p]) <= 0) {
        b = k;
        break;
      }
    if (a < 0 || b < 0) continue;
    auto [it, fresh] = pair_index.emplace(std::make_pair(a, b), int(s.pairs.size()));
    if (fresh) s.pairs.push_back({a, b});
    s.owner[p] = it->second;
  }
  return s;
}

/// Pixels of @p comp where a connector of radius @p r fits on both sides.
std::vector<int> feasible_sites(const PlacementInput& in, const Cut& cut, const Section& s,
                                const std::vector<int>& comp, const ConnectorSpec& spec, double r) {
  const Vec3 n = cut.plane.normal;
  const double fp = spec.footprint(r), reach = spec.reach(r);
  const double step = std::max(0.5 * in.solid.voxel_size(), 0.25 * reach);
  const int steps = int(std::ceil(reach / step));
  // φ is 1-Lipschitz: between axis samples it can rise by at most half a step.
  const double need = -(fp + 0.5 * reach / steps);
  const auto& [a, b] = s.pairs[size_t(s.owner[comp[0]])];
  const Part& neg = *in.tree.leaves[a];
  const Part& pos = *in.tree.leaves[b];
  std::vector<int> candidates;
  for (int c : comp) {
    const Vec3 p = s.at(c % s.nu, c / s.nu);
    if (other_bounds(neg, cut.plane, p) > -fp || other_bounds(pos, cut.plane, p) > -fp ||
        other_bounds(neg, cut.plane, p - n * reach) > -fp ||
        other_bounds(pos, cut.plane, p + n * reach) > -fp)
      continue;
    candidates.push_back(c);
  }
  std::vector<Vec3> q;
  q.reserve(candidates.size() * size_t(2 * steps + 1));
  for (int c : candidates) {
    const Vec3 p = s.at(c % s.nu, c / s.nu);
    for (int k = -steps; k <= steps; ++k) q.push_back(p + n * (reach * k / steps));
  }
  const std::vector<double> phi = in.solid.sample(q);
  std::vector<int> out;
  for (size_t i = 0; i < candidates.size(); ++i) {
    bool ok = true;
    for (int k = 0; k <= 2 * steps && ok; ++k) ok = phi[i * size_t(2 * steps + 1) + k] < need;
    if (ok) out.push_back(candidates[i]);
  }
  return out;
}

/// Does the leaf, with these peg tips added, still fit the printer? Its search box (which ends
/// at its cut faces) grows to take in the tips, which are the pegs' exact corners.
bool fits_with(const PlacementInput& in, const Part& leaf, const std::vector<Vec3>& extra) {
  OrientedBox b = leaf.obb;
  for (const Vec3& p : extra)
    for (int a = 0; a < 3; ++a) {
      const double t = vdbops::dot(b.frame.axis[a], p);
      b.lo[a] = std::min(b.lo[a], t);
      b.hi[a] = std::max(b.hi[a], t);
    }
  return fits_printer(b.size(), in.printer, in.rotate);
}

/// The anneal site of a connector of radius @p r at lattice pixel @p c of a section.
AnnealSite make_site(const Section& s, int c, const Cut& cut, const ConnectorSpec& spec, double r,
                     int component) {
  AnnealSite site;
  site.position = s.at(c % s.nu, c / s.nu);
  const double half = spec.depth(r) + spec.clearance;
  site.a = site.position - cut.plane.normal * half;
  site.b = site.position + cut.plane.normal * half;
  site.radius = spec.footprint(r) - 0.5 * spec.wall;
  site.component = component;
  return site;
}

/// Pegs on the part with more cut faces first (it keeps a flat face for the bed; an end piece's
/// only flat face is its cut), then the smaller (more room left in the printer).
bool negative_side_first(const Part& p0, const Part& p1) {
  return p0.bounds.size() != p1.bounds.size() ? p0.bounds.size() > p1.bounds.size()
                                              : p0.volume <= p1.volume;
}

std::vector<vdbops::HalfSpace> other_faces(const Part& leaf, const vdbops::Plane& plane) {
  std::vector<vdbops::HalfSpace> out;
  for (const auto& hs : leaf.bounds)
    if (hs.plane != plane) out.push_back(hs);
  return out;
}

/// A component the annealer left bare (every site of it interferes with a chosen connector of
/// another cut) takes a smaller connector where one fits clear of every chosen one: nearest
/// its centre first. Adds the sites to @p problem and @p chosen.
void shrink_into_bare_components(const PlacementInput& in, const ConnectorSpec& spec,
                                 const std::vector<Section>& sections,
                                 const std::vector<std::vector<int>>& comp_pixels,
                                 std::vector<InterfaceComponent>& components,
                                 AnnealProblem& problem,
                                 std::vector<std::vector<int>>& comp_site_ids,
                                 std::vector<int>& chosen) {
  std::vector<char> covered(components.size(), 0);
  for (int k : chosen) covered[size_t(problem.sites[k].component)] = 1;
  for (size_t g = 0; g < components.size(); ++g) {
    InterfaceComponent& ic = components[g];
    if (covered[g] || comp_site_ids[g].empty() || ic.radius <= spec.min_radius) continue;
    const Cut& cut = in.tree.cuts[ic.cut];
    const Section& s = sections[size_t(ic.cut)];
    bool done = false;
    for (double r = spec.smaller(ic.radius); !done; r = spec.smaller(r)) {
      std::vector<int> sites = feasible_sites(in, cut, s, comp_pixels[g], spec, r);
      auto from_centre = [&](int c) {
        return vdbops::norm(s.at(c % s.nu, c / s.nu) - ic.centroid);
      };
      std::sort(sites.begin(), sites.end(),
                [&](int a, int b) { return from_centre(a) < from_centre(b); });
      for (int c : sites) {
        const AnnealSite site = make_site(s, c, cut, spec, r, int(g));
        if (std::any_of(chosen.begin(), chosen.end(),
                        [&](int k) { return sites_interfere(site, problem.sites[k]); }))
          continue;
        comp_site_ids[g].push_back(int(problem.sites.size()));
        chosen.push_back(int(problem.sites.size()));
        problem.sites.push_back(site);
        ic.radius = r;
        done = true;
        break;
      }
      if (r <= spec.min_radius) break;
    }
  }
  std::sort(chosen.begin(), chosen.end());
}

/// Connectors a component needs to hold its share of the cut's load with the safety factor
/// (at least the one it has). The shear and the pull-out of one connector of its radius.
int connectors_for_load(const InterfaceComponent& ic, const ConnectorSpec& spec,
                        const JointLoads& loads) {
  if (size_t(ic.cut) >= loads.tension_mpa.size() || ic.radius <= 0) return 1;
  const JointCapacity one = joint_capacity(1, ic.radius, spec.type, spec, loads.material_shear_mpa);
  const JointLoad load =
      joint_load(one, loads.tension_mpa[ic.cut], loads.shear_mpa[ic.cut], ic.area);
  double need = 1;
  if (load.tension_n > 0 && one.pull_n > 0)
    need = std::max(need, std::ceil(loads.safety * load.tension_n / one.pull_n));
  if (load.shear_n > 0 && one.shear_n > 0)
    need = std::max(need, std::ceil(loads.safety * load.shear_n / one.shear_n));
  return int(std::min(need, 1e6));
}

/// Where a component's connectors hold less than its load needs, adds free sites of it (clear
/// of every chosen one), each the farthest from the component's chosen ones: a wider
/// spread also resists the moment. Stops where no site is free.
void add_for_load(const ConnectorSpec& spec, const JointLoads& loads,
                  const std::vector<InterfaceComponent>& components, const AnnealProblem& problem,
                  const std::vector<std::vector<int>>& comp_site_ids, std::vector<int>& chosen) {
  if (loads.tension_mpa.empty()) return;
  std::vector<char> is_chosen(problem.sites.size(), 0);
  for (int k : chosen) is_chosen[size_t(k)] = 1;
  for (size_t g = 0; g < components.size(); ++g) {
    std::vector<int> mine;
    for (int k : comp_site_ids[g])
      if (is_chosen[size_t(k)]) mine.push_back(k);
    if (mine.empty()) continue;
    const int need = connectors_for_load(components[g], spec, loads);
    while (int(mine.size()) < need) {
      int best = -1;
      double best_d = -1;
      for (int k : comp_site_ids[g]) {
        if (is_chosen[size_t(k)] || std::any_of(chosen.begin(), chosen.end(), [&](int c) {
              return sites_interfere(problem.sites[k], problem.sites[c]);
            }))
          continue;
        double d = 1e300;
        for (int c : mine)
          d = std::min(d, vdbops::norm(problem.sites[k].position - problem.sites[c].position));
        if (d > best_d) {
          best_d = d;
          best = k;
        }
      }
      if (best < 0) break;
      is_chosen[size_t(best)] = 1;
      chosen.push_back(best);
      mine.push_back(best);
    }
  }
  std::sort(chosen.begin(), chosen.end());
}

/// A tongue and groove for bare component @p g, designed on the input's exact section, clear
/// of every connector of its two parts; on the preferred side whose part still fits the printer
/// with it (else the other).
/// @param thin  the component has no peg site at all (else its sites all interfere)
void add_tongue(const PlacementInput& in, const TongueInput& tongues, const ConnectorSpec& spec,
                const Section& s, const std::vector<int>& pixels, int g, bool thin,
                const std::map<int, const Part*>& by_id, std::map<int, std::vector<Vec3>>& tips,
                ConnectorPlan& plan) {
  InterfaceComponent& ic = plan.components[size_t(g)];
  if (!tongues.mesh) {
    ic.problem += "; " + tongues.why_not;
    return;
  }
  const Cut& cut = in.tree.cuts[ic.cut];
  const Part& p0 = *by_id.at(ic.parts[0]);
  const Part& p1 = *by_id.at(ic.parts[1]);
  TongueSite site;
  site.plane = cut.plane;
  site.u = s.u;
  site.v = s.v;
  site.origin = s.origin;
  site.pixel = s.pixel;
  for (int c : pixels) site.pixels.push_back({c % s.nu, c / s.nu});
  site.neg_other = other_faces(p0, cut.plane);
  site.pos_other = other_faces(p1, cut.plane);
  for (const Connector& k : plan.connectors) {
    const bool near =
        k.parts[0] == p0.id || k.parts[1] == p0.id || k.parts[0] == p1.id || k.parts[1] == p1.id;
    if (!near || k.type == ConnectorType::tongue) continue;
    const double half = spec.reach(k.radius);
    site.keep_out.push_back(
        {k.position - k.axis * half, k.position + k.axis * half, spec.footprint(k.radius)});
  }
  // Joints of the same two parts across one cut slide together along one line: the first
  // placed sets it (a peg's the normal, a leaning tongue's its wall). Then the preferred side
  // first, at full height, then shortened; leaned into the wall, then along the normal; the
  // first design whose part still fits the printer with it.
  const Connector* partner = nullptr;
  for (const Connector& k : plan.connectors)
    if (k.cut == ic.cut && std::minmax(k.parts[0], k.parts[1]) == std::minmax(p0.id, p1.id))
      partner = &k;
  const bool first_neg = negative_side_first(p0, p1);
  // One mesh pass for the lean: the other side's is its negation, exactly.
  const Vec3 lean = partner ? Vec3() : tongue_axis(site, *tongues.mesh, cut.plane.normal);
  bool designed = false;
  for (double height : {tongues.design.height, tongues.design.min_height})
    for (int attempt = 0; attempt < 2; ++attempt) {
      const bool male_neg = (attempt == 0) == first_neg;
      const Part& male = male_neg ? p0 : p1;
      const Vec3 normal = cut.plane.normal * (male_neg ? 1.0 : -1.0);
      std::vector<Vec3> axes;
      if (partner)
        axes.push_back(partner->axis * (vdbops::dot(partner->axis, normal) > 0 ? 1.0 : -1.0));
      else
        axes = {lean * (male_neg ? 1.0 : -1.0), normal};
      if (axes.size() == 2 && axes[0] == axes[1]) axes.pop_back();
      for (const Vec3& axis : axes) {
        TongueDesign d = tongues.design;
        d.height = height;
        const std::shared_ptr<const TongueShape> shape =
            TongueShape::design(site, axis, *tongues.mesh, tongues.orientation, spec.clearance, d);
        if (!shape) continue;
        designed = true;
        std::vector<Vec3> pts = tips[male.id];
        for (const Vec3& o : shape->outline_points())
          pts.push_back(shape->at_height(o, shape->height_mm()));
        if (!fits_with(in, male, pts)) continue;
        Connector c;
        c.cut = ic.cut;
        c.component = g;
        c.position = shape->anchor();
        c.axis = axis;
        c.spin = s.u;
        c.radius = 0.5 * shape->max_width_mm();
        c.type = ConnectorType::tongue;
        c.parts[0] = male.id;
        c.parts[1] = male_neg ? p1.id : p0.id;
        c.male_part = c.parts[0];
        c.female_part = c.parts[1];
        c.tongue = shape;
        tips[male.id] = pts;
        plan.connectors.push_back(c);
        ic.connectors = 1;
        ic.radius = c.radius;
        ic.problem.clear();
        return;
      }
    }
  if (designed)
    ic.problem += "; a tongue on either side would not fit the printer";
  else if (thin)
    ic.problem = fmt("too thin for a %.1f mm connector with %.1f mm walls or a %.1f mm tongue",
                     spec.min_radius, spec.wall, tongues.design.min_width) +
                 fmt(" (%.0f mm² section)", ic.area);
  else
    ic.problem += "; no room for a tongue clear of them";
}

}  // namespace

ConnectorPlan plan_connectors(const PlacementInput& in, const ConnectorSpec& spec,
                              const AnnealParams& anneal, const TongueInput& tongues,
                              const JointLoads& loads) {
  ConnectorPlan plan;
  if (spec.type == ConnectorType::none) return plan;
  const auto& leaves = in.tree.leaves;
  AnnealProblem problem;
  std::vector<std::vector<int>> comp_site_ids;  // per component: indices into problem.sites
  std::vector<std::vector<int>> comp_pixels;    // per component: its pixels on its cut's section
  std::vector<Section> sections;                // per cut
  const double pixel = std::min(in.solid.voxel_size(), std::max(0.5, 0.5 * spec.radius));
  for (int ci = 0; ci < int(in.tree.cuts.size()); ++ci) {
    const Cut& cut = in.tree.cuts[ci];
    sections.push_back(sample_section(in, ci, pixel));
    const Section& s = sections.back();
    for (auto& comp : grid_components(s.nu, s.nv, s.owner)) {
      InterfaceComponent ic;
      ic.cut = ci;
      const auto& [a, b] = s.pairs[size_t(s.owner[comp[0]])];
      ic.parts[0] = leaves[a]->id;
      ic.parts[1] = leaves[b]->id;
      ic.area = double(comp.size()) * pixel * pixel;
      for (int c : comp) ic.centroid += s.at(c % s.nu, c / s.nu);
      ic.centroid = ic.centroid * (1.0 / double(comp.size()));
      // Largest radius with room somewhere: from the spec's, scaled to the component, down.
      std::vector<int> sites;
      double r = std::min(spec.radius, std::max(spec.min_radius, 0.15 * std::sqrt(ic.area)));
      while (true) {
        sites = feasible_sites(in, cut, s, comp, spec, r);
        if (!sites.empty() || r <= spec.min_radius) break;
        r = spec.smaller(r);
      }
      comp_site_ids.emplace_back();
      if (sites.empty()) {
        ic.problem = fmt("too thin for a %.1f mm connector with %.1f mm walls (%.0f mm² section)",
                         spec.min_radius, spec.wall, ic.area);
      } else {
        ic.radius = r;
        for (int c : sites) {
          comp_site_ids.back().push_back(int(problem.sites.size()));
          problem.sites.push_back(
              make_site(s, c, cut, spec, r, int(problem.component_area.size())));
        }
      }
      // Components without sites stay out of the energy: no placement can change their term.
      problem.component_area.push_back(sites.empty() ? 1.0 : ic.area);
      problem.coverage_radius.push_back(coverage_radius(r, ic.area));
      plan.components.push_back(ic);
      comp_pixels.push_back(std::move(comp));
    }
  }
  plan.candidate_sites = int(problem.sites.size());
  const AnnealResult result = anneal_connectors(problem, anneal);
  std::vector<int> chosen = cover_bare_components(problem, result.chosen);
  plan.interfering_pairs = result.interfering_pairs;
  shrink_into_bare_components(in, spec, sections, comp_pixels, plan.components, problem,
                              comp_site_ids, chosen);
  add_for_load(spec, loads, plan.components, problem, comp_site_ids, chosen);
  plan.energy = chosen == result.chosen ? result.energy : placement_energy(problem, chosen, anneal);

  // Connectors per component, then which side carries the pegs.
  std::map<int, std::vector<Vec3>> tips;  // part id → peg tips assigned so far
  std::map<int, const Part*> by_id;
  for (const auto& l : leaves) by_id[l->id] = l.get();
  std::vector<int> chosen_of(problem.sites.size(), 0);
  for (int k : chosen) chosen_of[k] = 1;
  std::vector<int> bare;
  for (int g = 0; g < int(plan.components.size()); ++g) {
    InterfaceComponent& ic = plan.components[g];
    const Cut& cut = in.tree.cuts[ic.cut];
    std::vector<Connector> mine;
    for (int k : comp_site_ids[g]) {
      if (!chosen_of[k]) continue;
      Connector c;
      c.cut = ic.cut;
      c.component = g;
      c.position = problem.sites[k].position;
      c.radius = ic.radius;
      c.type = spec.type;
      c.parts[0] = ic.parts[0];
      c.parts[1] = ic.parts[1];
      c.axis = cut.plane.normal;
      mine.push_back(c);
    }
    if (mine.empty()) {
      if (ic.problem.empty())
        ic.problem = "every feasible site interferes with a connector of another cut";
      bare.push_back(g);
      continue;
    }
    ic.connectors = int(mine.size());
    if (spec.type == ConnectorType::prism) {
      // Pegs on the preferred side, else the other; else dowels: both faces stay flat and
      // nothing grows.
      const Part* p0 = by_id[ic.parts[0]];
      const Part* p1 = by_id[ic.parts[1]];
      const bool first_neg = negative_side_first(*p0, *p1);
      bool placed = false;
      for (int attempt = 0; attempt < 2 && !placed; ++attempt) {
        const bool male_neg = (attempt == 0) == first_neg;
        const Part* male = male_neg ? p0 : p1;
        std::vector<Vec3> pts = tips[male->id];
        std::vector<Connector> trial = mine;
        for (Connector& c : trial) {
          if (!male_neg) {
            c.axis = cut.plane.normal * -1.0;
            std::swap(c.parts[0], c.parts[1]);
          }
          c.male_part = c.parts[0];
          c.female_part = c.parts[1];
          c.spin = frame_on_normal(c.axis).axis[1];
          for (const Vec3& t : peg_tip_points(c, spec)) pts.push_back(t);
        }
        if (fits_with(in, *male, pts)) {
          tips[male->id] = pts;
          mine = trial;
          placed = true;
        }
      }
      if (!placed)
        for (Connector& c : mine) c.type = ConnectorType::dowel;
    }
    for (Connector& c : mine)
      if (c.type == ConnectorType::dowel) c.spin = frame_on_normal(c.axis).axis[1];
    plan.connectors.insert(plan.connectors.end(), mine.begin(), mine.end());
  }
  for (int g : bare)
    add_tongue(in, tongues, spec, sections[size_t(plan.components[g].cut)], comp_pixels[g], g,
               comp_site_ids[g].empty(), by_id, tips, plan);
  return plan;
}

}  // namespace chopper
