// Result files of a run: summary.json, history.csv, surface.csv (SI units).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "wearsim/results.hpp"
#include "wearsim/scene.hpp"

namespace wearsim {

// summary.json: the keys of ImpactResult (wear_volume, wear_volume_normal, ..., wall_time).
std::string summary_json(const Scene& scene, const ImpactResult& result);
void write_summary_json(const std::filesystem::path& file, const Scene& scene,
                        const ImpactResult& result);

// surface.csv: one row per sphere: index, x, y, z, z0, depth (= z0 - z).
void write_surface_csv(const std::filesystem::path& file, const SurfaceSnapshot& surface);

// history.csv, streamed while the run goes on.
class HistoryCsvWriter final : public HistoryObserver {
public:
    explicit HistoryCsvWriter(const std::filesystem::path& file);
    void on_sample(const HistorySample& s) override;

private:
    std::ofstream out_;
};

}  // namespace wearsim
