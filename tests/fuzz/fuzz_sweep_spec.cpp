// Sweep --vary specs and --cases CSV files, planned against a fixed valid scene
// (tests/cli/tiny_valid.toml). The input is one `--vary KEY=SPEC` per line (a line "aims=N",
// N 0-8, gives --aims N), then optionally a line "#--cases" and the text of a cases file.
// The plan is made and a few of its cases turned into scenes (not run: fuzz_resume runs cases).
#include "fuzz_common.hpp"

#include <wearsim/sweep.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path scene = WEARSIM_SOURCE_DIR "/tests/cli/tiny_valid.toml";
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const auto [vary, cases_lines] = fuzz::split_at_marker(input, "#--cases");
    const bool has_cases = input.find("#--cases") != std::string_view::npos &&
                           vary.size() < input.size();
    fuzz::refused_or_ran([&, &vary = vary, &cases_lines = cases_lines] {
        std::vector<wearsim::SweepAxis> axes;
        int aims = 0;
        for (std::size_t pos = 0; pos < vary.size();) {
            const std::size_t end = std::min(vary.find('\n', pos), vary.size());
            const std::string_view line = vary.substr(pos, end - pos);
            pos = end + 1;
            if (line.starts_with("aims=")) {
                int n = 0;
                std::from_chars(line.data() + 5, line.data() + line.size(), n);
                aims = std::clamp(n, 0, 8);
                continue;
            }
            axes.push_back(wearsim::parse_vary(line));
            for (const auto& point : axes.back().points)
                for (const wearsim::SweepValue& v : point)
                    fuzz::check(!v.text.empty() && !v.si.empty(), "a swept value is not empty");
        }
        if (has_cases) {
            std::string text;
            for (const std::string_view l : cases_lines) (text += l) += '\n';
            const auto file = fuzz::work_dir() / "cases.csv";
            fuzz::write_bytes(file, text.data(), text.size());
            axes.push_back(wearsim::read_cases_csv(file));
            const wearsim::SweepAxis& a = axes.back();
            fuzz::check(!a.keys.empty() && !a.points.empty(), "a cases file has keys and rows");
            for (const auto& point : a.points)
                fuzz::check(point.size() == a.keys.size(), "a row has one value per key");
        }
        const wearsim::SweepPlan plan(scene, {}, axes, aims);
        fuzz::check(plan.cases() == plan.points() * plan.aims_per_point(), "cases = points x aims");
        (void)plan.header();
        (void)plan.results_columns();
        const std::size_t n = plan.cases();
        for (const std::size_t id : {std::size_t{0}, n / 2, n - 1}) {
            fuzz::refused_or_ran([&] {
                (void)plan.point_values(id / plan.aims_per_point());
                const wearsim::Scene s = plan.case_scene(id);
                if (aims > 0) {
                    fuzz::check(std::isfinite(s.impact.aim[0]) &&
                                    std::isfinite(s.impact.aim[1]),
                                "an aimed case has a finite aim point");
                }
            });
        }
    });
    return 0;
}
