#include "label_placement.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "src/search/obb.h"

namespace chopper {

using vdbops::Vec3;

namespace {

/// The part on the other side of face @p hs of @p leaf at point @p p.
int partner_at(const BspTree& tree, const Part& leaf, const vdbops::HalfSpace& hs, const Vec3& p) {
  for (const auto& other : tree.leaves) {
    if (other.get() == &leaf) continue;
    bool faces = false, inside = true;
    for (const auto& b : other->bounds) {
      if (b.plane == hs.plane)
        faces = b.side != hs.side;
      else
        inside = inside && b.distance(p) <= 0;
    }
    if (faces && inside) return other->id;
  }
  return -1;
}

}  // namespace

std::vector<PartLabel> place_labels(const vdbops::SdfGrid& solid,
                                    const vdbops::SolidSamples& samples, const BspTree& tree,
                                    const std::vector<Connector>& connectors,
                                    const ConnectorSpec& spec, const std::map<int, int>& number,
                                    const LabelSettings& set, std::vector<std::string>* skipped) {
  const double h = solid.voxel_size();
  const double pixel = std::min(h, 1.0);
  // Leaves are independent: placed in parallel, collected in leaf order.
  std::vector<std::vector<PartLabel>> per_leaf(tree.leaves.size());
  std::vector<std::vector<std::string>> skipped_per_leaf(tree.leaves.size());
  tbb::parallel_for(size_t(0), tree.leaves.size(), [&](size_t li) {
    const Part& leaf = *tree.leaves[li];
    if (!number.count(leaf.id)) return;
    std::vector<PartLabel>& labels = per_leaf[li];
    for (const auto& hs : leaf.bounds) {
      const int cut = tree.cut_above(leaf.id, hs.plane);
      const Vec3 out = hs.outward();
      const Frame f = frame_on_normal(out);
      const Vec3 right = f.axis[1], up = vdbops::cross(out, right);
      // The face's extent from the part's samples next to the plane.
      double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
      for (uint32_t i : leaf.interior) {
        const Vec3 p = samples.interior[i].d();
        if (hs.distance(p) < -h) continue;
        u0 = std::min(u0, vdbops::dot(right, p));
        u1 = std::max(u1, vdbops::dot(right, p));
        v0 = std::min(v0, vdbops::dot(up, p));
        v1 = std::max(v1, vdbops::dot(up, p));
      }
      if (u0 > u1) continue;
      const int nu = int((u1 - u0) / pixel) + 1, nv = int((v1 - v0) / pixel) + 1;
      const Vec3 origin = hs.plane.normal * hs.plane.offset + right * u0 + up * v0;
      std::vector<Vec3> pts(size_t(nu) * nv);
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i)
          pts[size_t(j) * nu + i] = origin + right * (i * pixel) + up * (j * pixel);
      const std::vector<double> phi = solid.sample(pts);
      std::vector<const Connector*> on_face;
      for (const Connector& k : connectors)
        if (hs.plane == tree.cuts[k.cut].plane) on_face.push_back(&k);
      // Room at each face point: to the model's surface, the part's other cuts, the pockets.
      double best = 0;
      size_t best_at = 0;
      for (size_t c = 0; c < pts.size(); ++c) {
        double room = -phi[c];
        for (const auto& b : leaf.bounds)
          if (b.plane != hs.plane) room = std::min(room, -b.distance(pts[c]));
        if (room <= best) continue;
        for (const Connector* k : on_face)
          room = std::min(room, vdbops::norm(k->position - pts[c]) - spec.footprint(k->radius));
        if (room > best) {
          best = room;
          best_at = c;
        }
      }
      const Vec3 at = pts.empty() ? Vec3() : pts[best_at];
      const int partner = partner_at(tree, leaf, hs, at + out * (0.5 * h));
      const std::string text =
          std::to_string(number.at(leaf.id)) +
          (partner >= 0 && number.count(partner) ? "-" + std::to_string(number.at(partner)) : "");
      // The largest text whose box fits the room there, within the limits.
      const double margin = 0.5 + set.stroke;
      double height = set.max_height;
      auto half_diagonal = [&](double hgt) {
        const double w = text_width(text, hgt) + set.stroke;
        return 0.5 * std::hypot(w, hgt + set.stroke);
      };
      while (height >= set.min_height && half_diagonal(height) + margin > best) height -= 0.5;
      if (height < set.min_height || phi.empty()) {
        skipped_per_leaf[li].push_back("part " + std::to_string(number.at(leaf.id)) + ", cut " +
                                       std::to_string(cut) + ": no room for a label on this face");
        continue;
      }
      PartLabel l;
      l.part = leaf.id;
      l.cut = cut;
      l.text = text;
      l.at.center = at;
      l.at.right = right;
      l.at.up = up;
      l.at.out = out;
      l.at.height = height;
      l.at.stroke = set.stroke;
      l.at.depth = set.depth;
      l.at.emboss = set.emboss;
      labels.push_back(l);
    }
  });
  std::vector<PartLabel> labels;
  for (size_t li = 0; li < per_leaf.size(); ++li) {
    labels.insert(labels.end(), per_leaf[li].begin(), per_leaf[li].end());
    if (skipped)
      skipped->insert(skipped->end(), skipped_per_leaf[li].begin(), skipped_per_leaf[li].end());
  }
  return labels;
}

}  // namespace chopper
