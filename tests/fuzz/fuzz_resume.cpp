// Resuming a sweep from an existing output directory: the input is the directory's
// results.csv (an earlier, possibly killed or edited run of resume_plan.hpp's 4-case sweep);
// run_sweep then resumes it, running the cases without a valid row. Properties: refused with
// InputError/RunError/IoError, or a complete sweep whose results.csv has the head and every
// case exactly once, in order, each row with every column, an "ok" row's results numbers.
#include "resume_plan.hpp"

#include "studies/sweep_table.hpp"  // split_csv_line (engine/src, internal)

#include <charconv>
#include <cstdint>
#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const wearsim::SweepPlan plan = fuzz::resume_plan();
    static const std::vector<std::string> columns = plan.results_columns();
    static const std::size_t first_result = 1 + plan.varied_keys().size() + 3;  // aims > 0
    const auto dir = fuzz::work_dir() / "sweep";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    fuzz::write_bytes(dir / "results.csv", data, size);
    fuzz::refused_or_ran([&] {
        wearsim::SweepOptions options;
        options.out = dir;
        options.threads = 1;
        const wearsim::SweepSummary summary = wearsim::run_sweep(plan, options);
        fuzz::check(summary.complete, "a resumed sweep that returns is complete");
        fuzz::check(summary.progress.done == plan.cases(), "every case is done");
        std::istringstream in(fuzz::read_text(dir / "results.csv"));
        std::string line;
        const std::size_t head = plan.header().size() + 1;
        std::size_t line_no = 0, next_case = 0;
        while (std::getline(in, line)) {
            if (line_no++ < head) continue;
            const auto fields = wearsim::detail::split_csv_line(line);
            fuzz::check(fields && fields->size() == columns.size(), "a row has every column");
            fuzz::check((*fields)[0] == std::to_string(next_case), "every case once, in order");
            if (fields->back() == "ok")
                for (std::size_t k = first_result; k + 1 < fields->size(); ++k) {
                    double v = 0;
                    const std::string& f = (*fields)[k];
                    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
                    fuzz::check(!f.empty() && ec == std::errc() && end == f.data() + f.size(),
                                "an ok row's results are numbers");
                }
            ++next_case;
        }
        fuzz::check(next_case == plan.cases(), "results.csv has a row for every case");
        fuzz::check(std::filesystem::exists(dir / "points.csv"), "points.csv is written");
    });
    return 0;
}
