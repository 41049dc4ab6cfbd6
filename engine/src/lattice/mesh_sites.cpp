// Sites, normals, areas and the volume of a triangle mesh (the rules are in mesh_sites.hpp).
#include "lattice/mesh_sites.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "lattice/mesh_target.hpp"
#include "lattice/surface.hpp"
#include "util/text.hpp"
#include "wearsim/kernels/wear.hpp"
#include "wearsim/error.hpp"

namespace wearsim {
namespace {

// The sum vanishes (relative to the weights' sum): no normal at vertex v.
Eigen::Vector3d unit_or_fail(const Eigen::Vector3d& sum, double weights, const TriangleMesh& mesh,
                             std::size_t v) {
    const double norm = sum.norm();
    if (!(norm > 1e-12 * weights)) {
        const Eigen::Vector3d& p = mesh.vertices[v];
        throw InputError("surface.mesh_sites", detail::quote("vertices"),
                         "a mesh whose every vertex has a normal: the normals of the facets at "
                         "vertex " + std::to_string(v + 1) + " (" + detail::shortest_number(p.x()) +
                             ", " + detail::shortest_number(p.y()) + ", " +
                             detail::shortest_number(p.z()) +
                             ") cancel (a fin or a sheet of no thickness)");
    }
    return sum / norm;
}

const Eigen::Vector3d& corner(const TriangleMesh& mesh, const std::array<std::uint32_t, 3>& f,
                              std::size_t i) {
    return mesh.vertices[f[i % 3]];
}

}  // namespace

std::vector<Eigen::Vector3d> facet_area_vectors(const TriangleMesh& mesh) {
    std::vector<Eigen::Vector3d> out;
    out.reserve(mesh.facets.size());
    for (const auto& f : mesh.facets) {
        const Eigen::Vector3d& a = corner(mesh, f, 0);
        out.push_back(0.5 * (corner(mesh, f, 1) - a).cross(corner(mesh, f, 2) - a));
    }
    return out;
}

std::vector<Eigen::Vector3d> vertex_normals_area_weighted(const TriangleMesh& mesh) {
    std::vector<Eigen::Vector3d> sum(mesh.vertices.size(), Eigen::Vector3d::Zero());
    std::vector<double> weights(mesh.vertices.size(), 0.0);
    const std::vector<Eigen::Vector3d> area = facet_area_vectors(mesh);
    for (std::size_t k = 0; k < mesh.facets.size(); ++k)
        for (const std::uint32_t v : mesh.facets[k]) {
            sum[v] += area[k];
            weights[v] += area[k].norm();
        }
    for (std::size_t v = 0; v < sum.size(); ++v) sum[v] = unit_or_fail(sum[v], weights[v], mesh, v);
    return sum;
}

std::vector<Eigen::Vector3d> vertex_normals_angle_weighted(const TriangleMesh& mesh) {
    std::vector<Eigen::Vector3d> sum(mesh.vertices.size(), Eigen::Vector3d::Zero());
    std::vector<double> weights(mesh.vertices.size(), 0.0);
    for (const auto& f : mesh.facets) {
        const Eigen::Vector3d& a = corner(mesh, f, 0);
        const Eigen::Vector3d n = (corner(mesh, f, 1) - a).cross(corner(mesh, f, 2) - a).normalized();
        for (std::size_t i = 0; i < 3; ++i) {
            const Eigen::Vector3d e1 = corner(mesh, f, i + 1) - corner(mesh, f, i);
            const Eigen::Vector3d e2 = corner(mesh, f, i + 2) - corner(mesh, f, i);
            const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
            sum[f[i]] += angle * n;
            weights[f[i]] += angle;
        }
    }
    for (std::size_t v = 0; v < sum.size(); ++v) sum[v] = unit_or_fail(sum[v], weights[v], mesh, v);
    return sum;
}

std::vector<double> vertex_areas_barycentric(const TriangleMesh& mesh) {
    std::vector<double> out(mesh.vertices.size(), 0.0);
    const std::vector<Eigen::Vector3d> area = facet_area_vectors(mesh);
    for (std::size_t k = 0; k < mesh.facets.size(); ++k)
        for (const std::uint32_t v : mesh.facets[k]) out[v] += area[k].norm() / 3.0;
    return out;
}

std::vector<double> vertex_areas_mixed_voronoi(const TriangleMesh& mesh) {
    std::vector<double> out(mesh.vertices.size(), 0.0);
    for (const auto& f : mesh.facets) {
        // Per corner i: the edges to the next corners, and the cotangent of its angle.
        std::array<Eigen::Vector3d, 3> to_next, to_prev;
        std::array<double, 3> cot{}, dot{};
        for (std::size_t i = 0; i < 3; ++i) {
            to_next[i] = corner(mesh, f, i + 1) - corner(mesh, f, i);
            to_prev[i] = corner(mesh, f, i + 2) - corner(mesh, f, i);
            dot[i] = to_next[i].dot(to_prev[i]);
            cot[i] = dot[i] / to_next[i].cross(to_prev[i]).norm();
        }
        const double area = 0.5 * to_next[0].cross(to_prev[0]).norm();
        const bool obtuse = dot[0] < 0.0 || dot[1] < 0.0 || dot[2] < 0.0;
        for (std::size_t i = 0; i < 3; ++i) {
            if (obtuse) {
                out[f[i]] += dot[i] < 0.0 ? area / 2.0 : area / 4.0;
            } else {
                // The edge to the next corner faces the corner after it, and the other way.
                out[f[i]] += (to_next[i].squaredNorm() * cot[(i + 2) % 3] +
                              to_prev[i].squaredNorm() * cot[(i + 1) % 3]) /
                             8.0;
            }
        }
    }
    return out;
}

namespace {

// A panel's frame: the least rotation taking +z to n (about z x n; from -z, its second axis
// turned, where n_z < 0), so a panel of normal +z gets the flat's axes; origin the foot c n.
struct PanelFrame {
    Eigen::Vector3d n, e1, e2, o;
};
PanelFrame panel_frame(const Eigen::Vector3d& n, double c) {
    const bool up = n.z() >= 0.0;
    const Eigen::Vector3d m = up ? n : Eigen::Vector3d(-n);
    const double k = 1.0 / (1.0 + m.z());
    PanelFrame f;
    f.n = n;
    f.e1 = Eigen::Vector3d(1.0 - m.x() * m.x() * k, -m.x() * m.y() * k, -m.x());
    f.e2 = Eigen::Vector3d(-m.x() * m.y() * k, 1.0 - m.y() * m.y() * k, -m.y());
    if (!up) f.e2 = -f.e2;
    f.o = c * n;
    return f;
}

double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
    return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

// A polygon's area and centroid (counter-clockwise: area > 0).
struct Piece {
    double area = 0;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};
Piece polygon_piece(const std::vector<Eigen::Vector2d>& p) {
    Piece out;
    double twice = 0;
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector2d& a = p[i];
        const Eigen::Vector2d& b = p[(i + 1) % p.size()];
        const double w = a.x() * b.y() - b.x() * a.y();
        twice += w;
        c += w * (a + b);
    }
    out.area = 0.5 * twice;
    if (twice != 0.0) out.centroid = c / (3.0 * twice);
    return out;
}

// The polygon p clipped to the left of the line a -> b (Sutherland-Hodgman).
void clip_left(std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
               std::vector<Eigen::Vector2d>& scratch) {
    scratch.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector2d& u = p[i];
        const Eigen::Vector2d& v = p[(i + 1) % p.size()];
        const double su = orient(a, b, u), sv = orient(a, b, v);
        if (su >= 0.0) scratch.push_back(u);
        if ((su >= 0.0) != (sv >= 0.0)) scratch.push_back(u + (su / (su - sv)) * (v - u));
    }
    p.swap(scratch);
}

struct Hit {
    std::int64_t I, J;
    Eigen::Vector2d p;
    double area;  // a_s when its cell lies inside its facet, else 0 (its parts: LatticePiece)
};
struct LatticePiece {  // a lattice cell's part in one facet
    std::int64_t I, J;
    double area;
    Eigen::Vector2d centroid;
};

}  // namespace

MeshSites lattice_sites(const TriangleMesh& mesh, double spacing, const std::string& file) {
    const LatticeGeometry L = LatticeGeometry::of_spacing(spacing);
    const double a_s = kernels::lattice_area_per_sphere(spacing);
    const double rho = spacing / std::sqrt(3.0);  // the lattice cell's (a hexagon's) circumradius
    const std::string value = detail::shortest_number(spacing) + " m";
    const auto refuse = [&](const std::string& why) {
        throw InputError("surface.spacing", value,
                         "a spacing at which the mesh " + detail::quote(file) + " (surface.mesh, "
                         "surface.mesh_sites = \"lattice\") holds " + why);
    };
    const std::size_t F = mesh.facets.size();
    const std::vector<Eigen::Vector3d> area_vector = facet_area_vectors(mesh);
    std::vector<Eigen::Vector3d> normal(F);
    for (std::size_t f = 0; f < F; ++f) {
        const auto& t = mesh.facets[f];
        const Eigen::Vector3d& p0 = mesh.vertices[t[0]];
        // as the first touch computes it (mesh_target.cpp mesh_first_touch): the same bits
        normal[f] = (mesh.vertices[t[1]] - p0).cross(mesh.vertices[t[2]] - p0).normalized();
    }
    {  // the lattice's count by the area first: a mesh far too large is refused before any work
        double total = 0;
        for (const Eigen::Vector3d& a : area_vector) total += a.norm();
        if (!(total / a_s <= static_cast<double>(kMaxLatticeSites)))
            refuse("at most 1e7 sites (its area " + detail::shortest_number(total) +
                   " m^2 holds about " + detail::shortest_number(std::round(total / a_s)) +
                   ": a larger spacing or a smaller mesh)");
    }

    // the facet across each edge (a manifold mesh: at most one, io/stl.hpp)
    std::unordered_map<std::uint64_t, std::uint32_t> first_of_edge;
    std::vector<std::array<std::int64_t, 3>> across(F, {-1, -1, -1});
    const auto edge_key = [](std::uint32_t a, std::uint32_t b) {
        return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
    };
    for (std::size_t f = 0; f < F; ++f)
        for (int k = 0; k < 3; ++k) {
            const auto key = edge_key(mesh.facets[f][k], mesh.facets[f][(k + 1) % 3]);
            const auto [it, fresh] = first_of_edge.emplace(key, static_cast<std::uint32_t>(f));
            if (fresh) continue;
            const std::uint32_t g = it->second;
            across[f][k] = g;
            for (int m = 0; m < 3; ++m)
                if (edge_key(mesh.facets[g][m], mesh.facets[g][(m + 1) % 3]) == key) across[g][m] = f;
        }

    // The panels: from each facet not yet in one, the largest first (its normal the best
    // determined), the facets across its edges within 1e-4 d of its plane, facing its side (a
    // binary STL's floats round each coordinate by up to 6e-8 of its magnitude: at d = 0.6 mm a
    // tilted face within about 0.5 m of the origin stays one panel; a site is at most 60 nm off
    // its facet).
    std::vector<std::size_t> by_area(F);
    std::iota(by_area.begin(), by_area.end(), std::size_t{0});
    std::stable_sort(by_area.begin(), by_area.end(), [&](std::size_t a, std::size_t b) {
        return area_vector[a].squaredNorm() > area_vector[b].squaredNorm();
    });
    const double tolerance = 1e-4 * spacing;
    std::vector<std::int64_t> panel_of(F, -1);
    std::vector<std::vector<std::size_t>> members;
    std::vector<PanelFrame> frames;
    for (const std::size_t seed : by_area) {
        if (panel_of[seed] >= 0) continue;
        const Eigen::Vector3d n = normal[seed];
        const double c = n.dot(mesh.vertices[mesh.facets[seed][0]]);
        const auto id = static_cast<std::int64_t>(members.size());
        std::vector<std::size_t> m{seed};
        panel_of[seed] = id;
        for (std::size_t q = 0; q < m.size(); ++q)
            for (const std::int64_t g : across[m[q]]) {
                if (g < 0 || panel_of[g] >= 0 || !(normal[g].dot(n) > 0.0)) continue;
                bool in_plane = true;
                for (const std::uint32_t v : mesh.facets[g])
                    in_plane = in_plane && std::abs(n.dot(mesh.vertices[v]) - c) <= tolerance;
                if (!in_plane) continue;
                panel_of[g] = id;
                m.push_back(static_cast<std::size_t>(g));
            }
        std::sort(m.begin(), m.end());
        members.push_back(std::move(m));
        frames.push_back(panel_frame(n, c));
    }
    // site order: the panels by their first facet in the file
    std::vector<std::size_t> order(members.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return members[a].front() < members[b].front(); });

    MeshSites s;
    struct Orphan {  // a part of the surface no site of its panel stands for
        Eigen::Vector3d at;
        double area;
    };
    std::vector<Orphan> orphans;
    std::size_t rows_visited = 0, cells_visited = 0;
    const double kFar = static_cast<double>(LatticeGeometry::kSiteLimit);
    std::int32_t panel_index = -1;  // the panels that hold sites, in site order
    std::vector<Eigen::Vector2d> cell, scratch;
    for (const std::size_t pid : order) {
        const PanelFrame& fr = frames[pid];
        const auto lift = [&](const Eigen::Vector2d& p) -> Eigen::Vector3d {
            return fr.o + p.x() * fr.e1 + p.y() * fr.e2;
        };
        std::vector<Hit> hits;
        std::vector<LatticePiece> pieces;
        for (const std::size_t f : members[pid]) {
            const auto& id = mesh.facets[f];
            std::array<Eigen::Vector2d, 3> P;
            for (int k = 0; k < 3; ++k) {
                const Eigen::Vector3d w = mesh.vertices[id[k]] - fr.o;
                P[k] = Eigen::Vector2d(w.dot(fr.e1), w.dot(fr.e2));
            }
            const double projected = 0.5 * orient(P[0], P[1], P[2]);
            if (!(projected > 0.0)) {  // edge-on in the panel's plane: its area to a site
                const Eigen::Vector3d c = (mesh.vertices[id[0]] + mesh.vertices[id[1]] + mesh.vertices[id[2]]) / 3.0;
                orphans.push_back({c, area_vector[f].norm()});
                continue;
            }
            // the pieces' areas scaled to the facet's own (the same but for the projection)
            const double to_facet = area_vector[f].norm() / projected;
            const std::size_t first_piece = pieces.size();
            std::size_t whole_cells = 0;
            // inside by the half-open rule: each edge's side test from its lower-numbered
            // vertex (the same bits in both facets that share it), a point on an edge to the
            // facet that has the edge on its top-left (downward, or rightward when level)
            const auto inside = [&](const Eigen::Vector2d& p) {
                for (int k = 0; k < 3; ++k) {
                    const int u = k, w = (k + 1) % 3;
                    const double e = id[u] < id[w] ? orient(P[u], P[w], p) : -orient(P[w], P[u], p);
                    if (e < 0.0) return false;
                    if (e == 0.0) {
                        const Eigen::Vector2d D = P[w] - P[u];
                        if (!(D.y() < 0.0 || (D.y() == 0.0 && D.x() > 0.0))) return false;
                    }
                }
                return true;
            };
            const auto strictly_inside = [&](const Eigen::Vector2d& p) {
                return orient(P[0], P[1], p) > 0.0 && orient(P[1], P[2], p) > 0.0 &&
                       orient(P[2], P[0], p) > 0.0;
            };
            double xlo = P[0].x(), xhi = xlo, ylo = P[0].y(), yhi = ylo;
            for (const Eigen::Vector2d& q : P) {
                xlo = std::min(xlo, q.x()), xhi = std::max(xhi, q.x());
                ylo = std::min(ylo, q.y()), yhi = std::max(yhi, q.y());
            }
            const double ilo = std::ceil((xlo - rho) / L.row_pitch) - 1.0;
            const double ihi = std::floor((xhi + rho) / L.row_pitch) + 1.0;
            if (!(std::abs(ilo) < kFar && std::abs(ihi) < kFar && std::abs(ylo / spacing) < kFar &&
                  std::abs(yhi / spacing) < kFar))
                refuse("its facets within 2^30 spacings of the origin (the lattice's indices)");
            rows_visited += static_cast<std::size_t>(ihi - ilo + 1.0);
            if (rows_visited > kMaxLatticeRows)
                refuse("its facets across at most 1e8 rows of the lattice (they span more: a "
                       "larger spacing or a smaller mesh)");
            for (auto I = static_cast<std::int64_t>(ilo); I <= static_cast<std::int64_t>(ihi); ++I) {
                const double X = L.x(I);
                // the facet's extent along the row's cells, |x - X| <= rho (then every cell
                // clipped, every point tested exactly): on its edges
                double lo = std::numeric_limits<double>::infinity(), hi = -lo;
                for (int k = 0; k < 3; ++k) {
                    const Eigen::Vector2d &a = P[k], &b = P[(k + 1) % 3];
                    const double x0 = std::max(std::min(a.x(), b.x()), X - rho);
                    const double x1 = std::min(std::max(a.x(), b.x()), X + rho);
                    if (!(x0 <= x1)) continue;
                    for (const double x : {x0, x1}) {
                        if (a.x() == b.x()) {  // an edge along the row: both its ends
                            lo = std::min({lo, a.y(), b.y()}), hi = std::max({hi, a.y(), b.y()});
                            continue;
                        }
                        const double u = std::clamp((x - a.x()) / (b.x() - a.x()), 0.0, 1.0);
                        const double y = a.y() + u * (b.y() - a.y());
                        lo = std::min(lo, y), hi = std::max(hi, y);
                    }
                }
                if (!(lo <= hi)) continue;
                const double s0 = L.shift(I);
                const auto jlo = static_cast<std::int64_t>(std::floor((lo - 0.5 * spacing - s0) / spacing)) - 1;
                const auto jhi = static_cast<std::int64_t>(std::ceil((hi + 0.5 * spacing - s0) / spacing)) + 1;
                cells_visited += static_cast<std::size_t>(std::max<std::int64_t>(jhi - jlo + 1, 0));
                if (cells_visited > kMaxLatticeCells)
                    refuse("its facets across at most 5e7 cells of the lattice (they cut more: "
                           "facets thin across the lattice's rows and long along them; a larger "
                           "spacing or a smaller mesh)");
                for (std::int64_t J = jlo; J <= jhi; ++J) {
                    const Eigen::Vector2d q(X, L.y(I, J));
                    // the lattice cell, a hexagon of circumradius rho, flat along y, about q
                    cell = {Eigen::Vector2d(rho, 0.0), Eigen::Vector2d(0.5 * rho, 0.5 * spacing),
                            Eigen::Vector2d(-0.5 * rho, 0.5 * spacing), Eigen::Vector2d(-rho, 0.0),
                            Eigen::Vector2d(-0.5 * rho, -0.5 * spacing), Eigen::Vector2d(0.5 * rho, -0.5 * spacing)};
                    bool whole = true;
                    for (const Eigen::Vector2d& c : cell) whole = whole && strictly_inside(q + c);
                    // a cell inside the facet: its point a site, of the flat's a_s exactly (a
                    // plate's sites are the flat's); no other facet holds a part of it
                    if (whole || inside(q)) {
                        hits.push_back({I, J, q, whole ? a_s : 0.0});
                        if (s.position.size() + hits.size() > kMaxLatticeSites)
                            refuse("at most 1e7 sites (it holds more: a larger spacing or a smaller mesh)");
                    }
                    if (whole) {
                        ++whole_cells;
                        continue;
                    }
                    // clipped about q, so that the round-off is the cell's, not the distance's
                    // from the frame's origin
                    for (int k = 0; k < 3 && !cell.empty(); ++k)
                        clip_left(cell, P[k] - q, P[(k + 1) % 3] - q, scratch);
                    if (cell.size() < 3) continue;
                    const Piece piece = polygon_piece(cell);
                    if (piece.area > 0.0) pieces.push_back({I, J, piece.area, q + piece.centroid});
                }
            }
            // The facet's cut cells scaled so that with its whole ones they sum to its area: the
            // projection on the panel's plane and the clipping's round-off absorbed, the sum exact.
            double cut = 0;
            for (std::size_t k = first_piece; k < pieces.size(); ++k) cut += pieces[k].area;
            const double rest = area_vector[f].norm() - static_cast<double>(whole_cells) * a_s;
            const double scale = cut > 0.0 && rest > 0.0 ? rest / cut : to_facet;
            for (std::size_t k = first_piece; k < pieces.size(); ++k) pieces[k].area *= scale;
        }
        // the lattice's order; a point two facets claim (round-off at a vertex) once
        std::stable_sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) {
            return a.I != b.I ? a.I < b.I : a.J < b.J;
        });
        hits.erase(std::unique(hits.begin(), hits.end(),
                               [](const Hit& a, const Hit& b) { return a.I == b.I && a.J == b.J; }),
                   hits.end());
        if (!hits.empty()) ++panel_index;
        std::unordered_map<std::int64_t, std::size_t> site_of;
        for (const Hit& h : hits) {
            site_of.emplace(site_key(h.I, h.J), s.position.size());
            s.position.push_back(lift(h.p));
            s.normal.push_back(fr.n);
            s.area.push_back(h.area);
            s.panel.push_back(panel_index);
            s.cell.push_back(site_key(h.I, h.J));
        }
        // each cell's piece to its site, or (the cell's point outside the panel) to the site
        // nearest the piece (below)
        for (const LatticePiece& c : pieces) {
            const auto it = site_of.find(site_key(c.I, c.J));
            if (it != site_of.end()) s.area[it->second] += c.area;
            else orphans.push_back({lift(c.centroid), c.area});
        }
    }
    if (s.position.empty())
        refuse("a site (it holds none: its facets are smaller than the spacing)");
    MeshSites points;
    points.position = s.position;
    const detail::MeshTarget grid = detail::make_mesh_target(std::move(points), spacing);
    std::vector<char> kept(s.position.size(), 1);
    {
        // Where panels meet at a bend their lattices do not continue into each other: a site
        // closer than d/2 to a site of an earlier panel is merged into the nearest such (its
        // area added to it), so no two spheres nearly coincide there (two at one point would
        // double the contact).
        for (std::size_t i = 0; i < s.position.size(); ++i) {
            std::int32_t into = -1;
            double nearest = 0.5 * spacing;
            grid.for_each_candidate(s.position[i], 0.5 * spacing, [&](std::int32_t j) {
                const auto u = static_cast<std::size_t>(j);
                if (!kept[u] || s.panel[u] >= s.panel[i]) return;
                const double dist = (s.position[u] - s.position[i]).norm();
                if (dist < nearest || (dist == nearest && into >= 0 && j < into)) into = j, nearest = dist;
            });
            if (into < 0) continue;
            kept[i] = 0;
            s.area[static_cast<std::size_t>(into)] += s.area[i];
        }
    }
    // the orphans, each to the nearest site kept (the lower site on a tie)
    for (const Orphan& o : orphans) {
        std::int32_t best = -1;
        double best_d = std::numeric_limits<double>::infinity();
        const auto take = [&](std::int32_t i) {
            if (!kept[static_cast<std::size_t>(i)]) return;
            const double dist = (s.position[static_cast<std::size_t>(i)] - o.at).norm();
            if (dist < best_d || (dist == best_d && i < best)) best = i, best_d = dist;
        };
        // a search of radius r finds every site within r: the nearest once one is within r
        bool found = false;
        for (double r = spacing; !found && r < 1e300; r *= 2.0) {
            grid.for_each_candidate(o.at, r, take);
            found = best >= 0 && best_d <= r;
        }
        if (!found)
            for (std::int32_t i = 0; i < grid.size(); ++i) take(i);
        s.area[static_cast<std::size_t>(best)] += o.area;
    }
    std::size_t w = 0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
        if (!kept[i]) continue;
        s.position[w] = s.position[i];
        s.normal[w] = s.normal[i];
        s.area[w] = s.area[i];
        s.panel[w] = s.panel[i];
        s.cell[w] = s.cell[i];
        ++w;
    }
    s.position.resize(w);
    s.normal.resize(w);
    s.area.resize(w);
    s.panel.resize(w);
    s.cell.resize(w);
    return s;
}

MeshSites vertex_sites(const TriangleMesh& mesh) {
    MeshSites s;
    s.position = mesh.vertices;
    s.normal = vertex_normals_area_weighted(mesh);
    s.area = vertex_areas_barycentric(mesh);
    return s;
}

double median_edge_length(const TriangleMesh& mesh) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    edges.reserve(3 * mesh.facets.size());
    for (const auto& f : mesh.facets)
        for (int k = 0; k < 3; ++k)
            edges.emplace_back(std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]));
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    if (edges.empty()) return 0.0;
    std::vector<double> length(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e)
        length[e] = (mesh.vertices[edges[e].second] - mesh.vertices[edges[e].first]).norm();
    const auto mid = length.begin() + static_cast<std::ptrdiff_t>(length.size() / 2);
    std::nth_element(length.begin(), mid, length.end());
    return *mid;
}

void check_vertex_spacing(const TriangleMesh& mesh, double spacing, const std::string& file) {
    const double edge = median_edge_length(mesh);
    if (edge <= kVertexSpacingTolerance * spacing && edge * kVertexSpacingTolerance >= spacing)
        return;
    const auto m = [](double v) { return detail::shortest_number(v) + " m"; };
    throw InputError("surface.spacing", m(spacing),
                     "with surface.mesh_sites = \"vertices\" the spacing of the mesh's vertices "
                     "within a factor " + detail::shortest_number(kVertexSpacingTolerance) +
                         " (the median edge of " + detail::quote(file) + " is " + m(edge) +
                         "): give it, or surface.mesh_sites = \"lattice\" to lay sites at "
                         "surface.spacing over the facets");
}

double mesh_area(const TriangleMesh& mesh) {
    double sum = 0;
    for (const Eigen::Vector3d& a : facet_area_vectors(mesh)) sum += a.norm();
    return sum;
}

double enclosed_volume(const TriangleMesh& mesh) {
    if (mesh.vertices.empty()) return 0.0;
    Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
    for (const Eigen::Vector3d& p : mesh.vertices) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d o = 0.5 * (lo + hi);
    double six = 0;
    for (const auto& f : mesh.facets)
        six += (corner(mesh, f, 0) - o).dot((corner(mesh, f, 1) - o).cross(corner(mesh, f, 2) - o));
    return six / 6.0;
}

}  // namespace wearsim
