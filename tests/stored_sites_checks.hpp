#pragma once
// A check shared by the targets whose sites are all stored up front (a mesh, a height map:
// docs/shapes.md): the two step loops give the same impact to the bit, the same surface
// snapshot site by site, a snapshot whose sum of a_i s_i is the run's wear volume, and runs on
// one reused workspace that repeat the first (the reset puts every site back).
#include <gtest/gtest.h>

#include <bit>
#include <cstddef>
#include <cstdint>

#include "wearsim/impact.hpp"
#include "wearsim/stream.hpp"

namespace wearsim_test {

// The impact's results of both loops on a curved target (every kind: its sites are evaluated by
// the same functions in the same order in both): the wear, the rebound and the steps to the bit;
// the energy sums, added in another grouping by the fast loop, to 1e-12 of the impact energy.
inline void expect_loops_agree_on_results(const wearsim::ImpactResult& ref,
                                          const wearsim::ImpactResult& fast) {
    const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
    EXPECT_EQ(bits(fast.wear_volume), bits(ref.wear_volume));
    EXPECT_EQ(bits(fast.wear_volume_normal), bits(ref.wear_volume_normal));
    EXPECT_EQ(bits(fast.wear_volume_scratch), bits(ref.wear_volume_scratch));
    EXPECT_EQ(bits(fast.cor), bits(ref.cor));
    EXPECT_EQ(bits(fast.max_depth), bits(ref.max_depth));
    EXPECT_EQ(fast.steps, ref.steps);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(bits(fast.rebound_velocity[k]), bits(ref.rebound_velocity[k]));
        EXPECT_EQ(bits(fast.rebound_angular_velocity[k]), bits(ref.rebound_angular_velocity[k]));
    }
    const double e0 = ref.energy_initial.total();
    EXPECT_NEAR(fast.energy_balance_error, ref.energy_balance_error, 1e-12);
    EXPECT_NEAR(fast.energy_final.wear, ref.energy_final.wear, 1e-12 * e0);
    EXPECT_NEAR(fast.energy_final.friction, ref.energy_final.friction, 1e-12 * e0);
}

// A stored target that holds the flat's sites (a plate mesh, a plane height map, a plate of
// big facets with lattice sites) against the unbounded flat in the same loop: the same sites,
// normals +z, areas a_s (to rounding) and start, so the impact is the flat's but for the order of
// its sums (the curved loops' site order against the flat's lane sums): 1e-11 relative (measured
// 1e-15 to 1e-14), the same steps and contact count, the nominal normal +z.
inline void expect_flat_impact(const wearsim::ImpactResult& target, const wearsim::ImpactResult& flat) {
    ASSERT_GT(flat.wear_volume, 0.0);
    EXPECT_NEAR(target.wear_volume / flat.wear_volume, 1.0, 1e-11);
    EXPECT_NEAR(target.wear_volume_normal / flat.wear_volume_normal, 1.0, 1e-11);
    EXPECT_NEAR(target.cor / flat.cor, 1.0, 1e-11);
    EXPECT_NEAR(target.crater_depth / flat.crater_depth, 1.0, 1e-11);
    EXPECT_NEAR(target.max_depth / flat.max_depth, 1.0, 1e-11);
    EXPECT_EQ(target.max_contacts, flat.max_contacts);
    EXPECT_EQ(target.steps, flat.steps);
    ASSERT_TRUE(target.shape_impact.has_value());
    EXPECT_EQ(target.shape_impact->normal[2], 1.0);
}

// `ref` and `fast`: `scene` run (with run.surface_snapshot) in the reference and the fast loop.
inline void expect_loops_agree_on_stored_sites(const wearsim::Scene& scene,
                                               const wearsim::ImpactResult& ref,
                                               const wearsim::ImpactResult& fast) {
    const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
    expect_loops_agree_on_results(ref, fast);
    // every site stored up front, in site order, in both: the same surface to the bit
    ASSERT_EQ(fast.surface.x.size(), ref.surface.x.size());
    std::size_t moved = 0, same = 0;
    for (std::size_t i = 0; i < ref.surface.x.size(); ++i) {
        same += bits(fast.surface.x[i]) == bits(ref.surface.x[i]) &&
                bits(fast.surface.y[i]) == bits(ref.surface.y[i]) &&
                bits(fast.surface.z[i]) == bits(ref.surface.z[i]) &&
                bits(fast.surface.displacement[i]) == bits(ref.surface.displacement[i]);
        moved += ref.surface.displacement[i] > 0.0;
    }
    EXPECT_EQ(same, ref.surface.x.size());
    EXPECT_GT(moved, 20u);
    // the sum of a_i s_i over the snapshot is the run's WV (site order)
    double wv = 0;
    for (std::size_t i = 0; i < ref.surface.x.size(); ++i)
        wv += ref.surface.area[i] * ref.surface.displacement[i];
    EXPECT_EQ(bits(wv), bits(ref.wear_volume));
    // runs on one workspace (reset: the sites back where they started) are the first
    wearsim::Workspace w;
    for (const auto loop : {wearsim::StepLoop::neighbour_list, wearsim::StepLoop::reference,
                            wearsim::StepLoop::neighbour_list}) {
        wearsim::Scene again = scene;
        again.execution.step_loop = loop;
        const wearsim::ImpactResult r = wearsim::run_impact(again, w);
        EXPECT_EQ(bits(r.wear_volume), bits(ref.wear_volume));
        EXPECT_EQ(bits(r.cor), bits(ref.cor));
    }
}

// A stream in both loops on a curved target (docs/shapes.md, "Streams onto a sphere, a mesh or a
// height map"): each impact runs in the curved loops, which agree to the bit on the trajectory
// and the sites, and the stream's wear is summed from the sites' depths (not from the runs'
// energy sums): every row to the bit (stream.csv's text, which holds every column, and the wear
// volume's bits). With `stored` (a mesh, a height map: every site stored up front, listed by
// both) the final surface site by site too.
inline void expect_loops_agree_on_stream(const wearsim::StreamResult& ref,
                                         const wearsim::StreamResult& fast, bool ball, bool stored) {
    const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
    ASSERT_EQ(fast.impacts.size(), ref.impacts.size());
    for (std::size_t k = 0; k < ref.impacts.size(); ++k) {
        EXPECT_EQ(wearsim::stream_csv_row(fast.impacts[k], true, false, true, false, ball),
                  wearsim::stream_csv_row(ref.impacts[k], true, false, true, false, ball))
            << "impact " << k + 1;
        EXPECT_EQ(bits(fast.impacts[k].wear_volume), bits(ref.impacts[k].wear_volume));
    }
    if (!stored) return;
    ASSERT_EQ(fast.surface.x.size(), ref.surface.x.size());
    std::size_t same = 0;
    for (std::size_t i = 0; i < ref.surface.x.size(); ++i)
        same += bits(fast.surface.z[i]) == bits(ref.surface.z[i]) &&
                bits(fast.surface.x[i]) == bits(ref.surface.x[i]) &&
                bits(fast.surface.displacement[i]) == bits(ref.surface.displacement[i]);
    EXPECT_EQ(same, ref.surface.x.size());
}

// Impact 1 of a stream onto a shape, run by the stream (`stream`, of the scene's first impact
// only) and as the single impact of stream_impact_scene(scene, 1) on a fresh target (`single`):
// the same impact bit for bit (its wear the change of sum a_i^0 s_i from 0, the same sites in
// site order), and the local angle and contact point of the single impact's first touch.
inline void expect_first_row_is_the_single_impact(const wearsim::StreamResult& stream,
                                                  const wearsim::ImpactResult& single) {
    ASSERT_EQ(stream.impacts.size(), 1u);
    const wearsim::StreamImpact& row = stream.impacts[0];
    ASSERT_GT(single.wear_volume, 0.0);
    EXPECT_EQ(row.wear_volume, single.wear_volume);
    EXPECT_EQ(row.wear_volume_normal, single.wear_volume_normal);
    EXPECT_EQ(row.wear_volume_scratch, single.wear_volume_scratch);
    EXPECT_EQ(row.cor, single.cor);
    EXPECT_EQ(row.rebound_angle_deg, single.rebound_angle_deg);
    EXPECT_EQ(row.max_depth, single.max_depth);
    EXPECT_EQ(row.steps, single.steps);
    ASSERT_TRUE(single.shape_impact.has_value());
    EXPECT_EQ(row.local_angle_deg, single.shape_impact->local_angle_deg);
    EXPECT_EQ(row.contact_point, single.shape_impact->contact_point);
}

}  // namespace wearsim_test
