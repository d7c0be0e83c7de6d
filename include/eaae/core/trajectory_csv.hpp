#pragma once
// The SPEC trajectory file: header t,x,y,z,vx,vy,vz,ax,ay,az,yaw then one row per sample.
#include <iosfwd>
#include <string>
#include <vector>

#include "eaae/core/trajectory.hpp"

namespace eaae {

/// Parses the CSV text; `name` is the file name used in error messages. Throws InputError naming
/// the file and line on any defect (missing column, non-numeric or non-finite value, time not
/// strictly increasing, fewer than two rows, binary bytes, a span over a day, samples under
/// 1 us apart, a value beyond 1e6).
std::vector<TrajectorySample> ParseTrajectoryCsv(const std::string& text, const std::string& name);
/// Reads and parses a file; InputError when it cannot be read.
std::vector<TrajectorySample> ReadTrajectoryCsv(const std::string& path);
/// Writes the trajectory sampled every dt_s in the SPEC format.
void WriteTrajectoryCsv(std::ostream& out, const Trajectory& trajectory, double dt_s);

}  // namespace eaae
