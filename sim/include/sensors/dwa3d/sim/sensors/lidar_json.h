// Reading an Os0Config from a JSON file (the `--config` of `dwa3d-sim lidar`).
//
// The keys are those of the scenario's sensors.lidar section (the structs' Serialize,
// docs/parameters.md). Every key is optional (the struct's defaults fill in) except in list
// elements, and unknown keys are errors:
//   {"columns": 1024, "rate_hz": 10, "min_range_m": 0.3, "max_range_m": 50,
//    "motion_distortion": false,
//    "beam_metadata": "os0-32.json",   // Ouster metadata, relative to this file's folder
//    "faults": {"range_noise": true, "range_sigma_m": 0.015, "dropout_probability": 0.01,
//               "grazing_angle_rad": 1.4, "grazing_dropout_probability": 1,
//               "dust": [{"min_W": [0,0,0], "max_W": [1,1,1], "extinction_per_m": 0.5}],
//               "outages": [{"start_s": 1, "end_s": 2}],
//               "reduced_rates": [{"start_s": 0, "end_s": 10, "keep_every_n": 2}]}}
#pragma once

#include <filesystem>

#include "dwa3d/sim/sensors/lidar.h"

namespace dwa3d::sim::sensors {

// Throws SensorConfigError naming the file and the key (or the line of a JSON syntax error). The
// result is validated.
Os0Config LoadOs0ConfigJson(const std::filesystem::path& json_path);

}  // namespace dwa3d::sim::sensors
