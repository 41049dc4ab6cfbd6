// A stream's checkpoint image (stream_state.hpp); the surface inside it is a saved state of
// state.cpp, the bytes written and read by binary_image.hpp.
#include "protocols/stream_state.hpp"

#include <cmath>
#include <string_view>

#include "state/binary_image.hpp"
#include "state/state.hpp"
#include "wearsim/scene_file.hpp"

namespace wearsim::detail {
namespace {

constexpr std::string_view kMagic = "WEARSIM-STREAM";
constexpr std::uint32_t kVersion = 2;  // 2: the rows' build-up volumes; a state image of version 6
constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kTrailer = sizeof(std::uint64_t);

void put_bytes(Writer& w, const std::vector<std::uint8_t>& v) { w.put_array(v, v.size()); }
std::vector<std::uint8_t> get_bytes(Reader& r) {
    const std::size_t n = r.peek_length();
    if (n > r.remaining()) Reader::fail("it ends early");
    std::vector<std::uint8_t> v(n);
    r.get_array(v, n);
    return v;
}

// The doubles of a row, in the image's order.
template <class Row, class F>  // Row: StreamImpact or const StreamImpact
void for_each_double(Row& r, F&& f) {
    for (auto* v : {&r.aim_x, &r.aim_y, &r.speed, &r.angle, &r.radius, &r.mass, &r.wear_volume,
                    &r.wear_volume_normal, &r.wear_volume_scratch, &r.cumulative_wear_volume,
                    &r.cumulative_mass, &r.cor, &r.rebound_angle_deg, &r.max_depth, &r.ra, &r.rq,
                    &r.displaced_volume, &r.piled_volume, &r.removed_volume})
        f(*v);
}

}  // namespace

std::vector<std::uint8_t> stream_checkpoint_image(const Scene& scene, const Surface& surface,
                                                  const StreamCheckpoint& c) {
    std::vector<std::uint8_t> bytes;
    Writer w(bytes);
    for (char ch : kMagic) w.put(ch);
    w.put(kVersion);
    w.put(kByteOrder);
    const std::string echo = scene_to_toml(scene);
    put_bytes(w, std::vector<std::uint8_t>(echo.begin(), echo.end()));
    w.put(static_cast<std::uint64_t>(c.rows.size()));
    for (const StreamImpact& r : c.rows) {
        w.put(r.impact);
        for_each_double(r, [&](double v) { w.put(v); });
        w.put(r.steps);
        w.put(static_cast<std::uint8_t>(r.under_resolved));
    }
    put_bytes(w, c.reached);
    put_bytes(w, save_state(scene, surface, RunState{}, PendingWear{}, 0.0).bytes);
    // With build-up (wear.build_up): each row's removed_in_area, after the saved state (absent
    // without build-up, so the image of every other stream is as it was; an image of an earlier
    // engine without it reads as 0)
    if (scene.model.build_up != BuildUp::none)
        for (const StreamImpact& r : c.rows) w.put(r.removed_in_area);
    if (surface.curved.curved()) {
        // A shape's (docs/shapes.md, "Streams onto a tube"; absent on the flat, whose image is as
        // it was): the sites' x and y, which move with their depth along -n_i and are no array
        // of the saved state, the searches' bound and the applied volume, and each row's local
        // angle and phi (from the impact's first touch, not from the row's numbers), on a ball
        // also its azimuth, and its contact point.
        const std::size_t n = surface.spheres.size();
        w.put_array(surface.spheres.x, n);
        w.put_array(surface.spheres.y, n);
        w.put(surface.curved.sink);
        w.put(surface.curved.applied_volume);
        const bool ball = surface.curved.sphere.has_value();
        for (const StreamImpact& r : c.rows) {
            w.put(r.local_angle_deg), w.put(r.phi_deg);
            if (ball) w.put(r.azimuth_deg);
            for (const double v : r.contact_point) w.put(v);
        }
    }
    const std::uint64_t sum = checksum(bytes.data(), bytes.size());
    w.put(sum);
    return bytes;
}

StreamCheckpoint load_stream_checkpoint(const std::vector<std::uint8_t>& bytes, const Scene& scene,
                                        Surface& surface, const std::string& what) {
    if (bytes.size() < kMagic.size() + 8 + kTrailer) Reader::fail("it ends early");
    const std::size_t n = bytes.size() - kTrailer;
    Reader r(bytes, n);
    for (char ch : kMagic)
        if (r.get<char>() != ch) Reader::fail("it is not a wearsim stream checkpoint");
    if (const auto v = r.get<std::uint32_t>(); v != kVersion)
        Reader::fail("version " + std::to_string(v) + ", this engine reads version " +
                     std::to_string(kVersion));
    if (r.get<std::uint32_t>() != kByteOrder) Reader::fail("it was written with another byte order");
    std::uint64_t stored;
    std::memcpy(&stored, bytes.data() + n, kTrailer);
    if (stored != checksum(bytes.data(), n)) Reader::fail("its checksum does not match its contents");
    const std::vector<std::uint8_t> echo = get_bytes(r);
    if (std::string(echo.begin(), echo.end()) != scene_to_toml(scene))
        throw InputError(what, "", "the output directory of this stream scene: it holds the "
                                   "checkpoint of another scene (choose another --out, or delete "
                                   "its stream.state to start over)");
    StreamCheckpoint c;
    const auto rows = r.get<std::uint64_t>();
    constexpr std::size_t kRowBytes = 8 + 16 * 8 + 8 + 1;
    if (rows > r.remaining() / kRowBytes) Reader::fail("it ends early");
    if (scene.stream && rows > static_cast<std::uint64_t>(scene.stream->impacts))
        Reader::fail("it holds more impacts than the scene has");
    c.rows.resize(static_cast<std::size_t>(rows));
    for (std::size_t k = 0; k < c.rows.size(); ++k) {
        StreamImpact& row = c.rows[k];
        row.impact = r.get<std::int64_t>();
        if (row.impact != static_cast<std::int64_t>(k + 1)) Reader::fail("its impacts are out of order");
        for_each_double(row, [&](double& v) { v = r.get<double>(); });
        row.steps = r.get<std::int64_t>();
        row.under_resolved = r.get<std::uint8_t>() != 0;
    }
    c.reached = get_bytes(r);
    SavedState state;
    state.bytes = get_bytes(r);
    const bool curved = surface.curved.curved();
    // (a shape's image has its block after them: an image with build-up on a shape always has
    // them, no earlier engine ran one)
    if (scene.model.build_up != BuildUp::none && (curved || r.remaining() == 8 * c.rows.size()))
        for (StreamImpact& row : c.rows) row.removed_in_area = r.get<double>();
    if (!curved && !r.at_end()) Reader::fail("it has bytes after its end");
    RunState run;
    PendingWear pending;
    load_state(state, scene, surface, run, pending);
    if (!pending.sphere.empty()) Reader::fail("its surface has wear still to apply");
    if (c.reached.size() != surface.spheres.size())
        Reader::fail("its reached flags do not match its surface");
    if (curved) {  // a shape's block (stream_checkpoint_image)
        const bool ball = surface.curved.sphere.has_value();
        const std::size_t spheres = surface.spheres.size();
        r.get_array(surface.spheres.x, spheres);
        r.get_array(surface.spheres.y, spheres);
        surface.curved.sink = r.get<double>();
        surface.curved.applied_volume = r.get<double>();
        if (c.rows.size() > r.remaining() / (ball ? 48 : 40)) Reader::fail("it ends early");
        for (StreamImpact& row : c.rows) {
            row.local_angle_deg = r.get<double>();
            row.phi_deg = r.get<double>();
            if (ball) row.azimuth_deg = r.get<double>();
            for (double& v : row.contact_point) v = r.get<double>();
        }
        if (!r.at_end()) Reader::fail("it has bytes after its end");
        bool finite = std::isfinite(surface.curved.sink) && surface.curved.sink >= 0.0 &&
                      std::isfinite(surface.curved.applied_volume);
        for (const auto* v : {&surface.spheres.x, &surface.spheres.y})
            for (const double x : *v) finite = finite && std::isfinite(x);
        if (!finite) Reader::fail("it holds a number that is not finite");
    }
    return c;
}

}  // namespace wearsim::detail
