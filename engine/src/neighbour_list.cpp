// The fast step loop's working set (engine/src/neighbour_list.hpp).
#include "neighbour_list.hpp"

#include <algorithm>
#include <iterator>
#include <limits>

#include "wearsim/kernels/masked.hpp"

namespace wearsim::detail {

NeighbourList::NeighbourList(std::size_t capacity, std::size_t spheres, double list_radius,
                             double list_skin)
    : radius(list_radius), skin(list_skin) {
    capacity = static_cast<std::size_t>(
        kernels::padded_size(static_cast<std::int32_t>(capacity)));
    index.resize(capacity);
    Column* columns[] = {&x, &y, &z, &vz, &xi_x, &xi_y, &xi_z, &kt, &wear_normal, &wear_scratch,
                         &flow_vertical, &flow_lateral, &on_edge, &contact, &gap, &fx, &fy, &fz,
                         &tx, &ty, &tz, &strain_normal, &strain_tangential, &slip_work,
                         &stiffness_work, &normal_stiffness, &lever_work, &dz_normal,
                         &dz_scratch, &dz_work};
    constexpr std::size_t kLine = 8;  // doubles per cache line
    const std::size_t stride = (capacity + kLine - 1) / kLine * kLine + 3 * kLine;
    arena.assign(stride * std::size(columns), 0.0);
    for (std::size_t c = 0; c < std::size(columns); ++c) columns[c]->p = arena.data() + c * stride;
    touched.reserve(std::min(spheres, 8 * capacity));
    is_touched.assign(spheres, 0);
}

void NeighbourList::write_back(Surface& surface) const {
    SurfaceArrays& a = surface.spheres;
    for (std::int32_t k = 0; k < n; ++k) {
        const std::int32_t i = index[k];
        a.z[i] = z[k];
        a.vz[i] = vz[k];
        a.xi_x[i] = xi_x[k];
        a.xi_y[i] = xi_y[k];
        a.xi_z[i] = xi_z[k];
        a.kt[i] = kt[k];
        a.wear_normal[i] = wear_normal[k];
        a.wear_scratch[i] = wear_scratch[k];
        a.flow_vertical[i] = flow_vertical[k] != 0.0;
        a.flow_lateral[i] = flow_lateral[k] != 0.0;
    }
}

void NeighbourList::build(Surface& surface, const Eigen::Vector3d& p) {
    write_back(surface);
    const SurfaceArrays& a = surface.spheres;
    const double r2 = radius * radius;
    std::int32_t m = 0;
    surface.grid.for_each_range(p.x() - radius, p.x() + radius, p.y() - radius, p.y() + radius,
                                [&](std::int32_t begin, std::int32_t end) {
        for (std::int32_t i = begin; i < end; ++i) {
            const double dx = p.x() - a.x[i], dy = p.y() - a.y[i], dz = p.z() - a.z[i];
            if (dx * dx + dy * dy + dz * dz < r2) index[m++] = i;
        }
    });
    n = m;
    for (std::int32_t k = 0; k < n; ++k) {
        const std::int32_t i = index[k];
        x[k] = a.x[i];
        y[k] = a.y[i];
        z[k] = a.z[i];
        vz[k] = a.vz[i];
        xi_x[k] = a.xi_x[i];
        xi_y[k] = a.xi_y[i];
        xi_z[k] = a.xi_z[i];
        kt[k] = a.kt[i];
        wear_normal[k] = a.wear_normal[i];
        wear_scratch[k] = a.wear_scratch[i];
        flow_vertical[k] = a.flow_vertical[i] ? 1.0 : 0.0;
        flow_lateral[k] = a.flow_lateral[i] ? 1.0 : 0.0;
        on_edge[k] = a.on_edge[i] ? 1.0 : 0.0;
        // The wear still to apply is applied at the start of a step, before a rebuild, so
        // nothing is pending here.
        dz_normal[k] = dz_scratch[k] = dz_work[k] = 0.0;
        if (!is_touched[i]) {
            is_touched[i] = 1;
            touched.push_back(i);
        }
    }
    np = kernels::padded_size(n);
    for (std::int32_t k = n; k < np; ++k) {  // padding: never in contact, contributes 0
        x[k] = y[k] = std::numeric_limits<double>::infinity();
        z[k] = vz[k] = xi_x[k] = xi_y[k] = xi_z[k] = kt[k] = 0.0;
        dz_normal[k] = dz_scratch[k] = dz_work[k] = 0.0;
        contact[k] = on_edge[k] = 0.0;
    }
    centre = p;
    built = true;
    ++builds;
}

void NeighbourList::clear() {
    for (const std::int32_t i : touched) is_touched[i] = 0;
    touched.clear();
    n = np = 0;
    built = false;
    builds = 0;
}

}  // namespace wearsim::detail
