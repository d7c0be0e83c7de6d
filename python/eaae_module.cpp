// The Python module `eaae`: worlds, energy prediction, one decision, whole missions (with
// selection policies written in Python) and run folders, through the same functions the CLI
// uses, so the same inputs give the same fields.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>
#include <signal.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "eaae/core/error.hpp"
#include "eaae/core/version.hpp"
#include "eaae/experiments/api.hpp"
#include "eaae/experiments/replay.hpp"
#include "eaae/experiments/results.hpp"
#include "eaae/experiments/run_mcap.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/quadrotor_yaml.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "eaae/mission/mission_state.hpp"
#include "eaae/mission/team.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace eaae::python {
namespace {

// ------------------------------------------------------------------------------------------
// JSON <-> Python objects.

py::object ToPy(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float:
      return py::float_(j.get<double>());
    case json::value_t::string:
      return py::str(j.get<std::string>());
    case json::value_t::array: {
      py::list l;
      for (const json& e : j) l.append(ToPy(e));
      return l;
    }
    case json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = ToPy(it.value());
      return d;
    }
    default:
      return py::none();
  }
}

// A config dict as the YAML text the CLI's --config reads (JSON is YAML).
std::string ConfigText(const py::object& config) {
  if (config.is_none()) return "";
  if (!py::isinstance<py::dict>(config)) {
    throw InputError("config", 0, "must be a dict of sections, as a --config YAML file holds");
  }
  return py::module_::import("json").attr("dumps")(config).cast<std::string>();
}

MissionConfig MakeConfig(const py::object& config, const std::optional<std::string>& policy,
                         std::optional<std::uint64_t> seed, bool battery_for_soc) {
  MissionConfig c;
  const std::string text = ConfigText(config);
  if (!text.empty()) io::ApplyConfigYaml(text, "config", &c);
  if (policy) c.policy = *policy;
  if (seed) c.seed = *seed;
  if (battery_for_soc) c.battery.enabled = true;
  try {
    c.Finalize();
  } catch (const ParameterError& e) {
    throw InputError("config", 0, e.what());
  }
  return c;
}

// An array of doubles viewed in place (converted only when it is not already C-contiguous
// float64), with its shape checked.
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

void CheckShape(const Doubles& a, const char* name, py::ssize_t n, int columns) {
  const bool ok = columns == 0 ? (a.ndim() == 1 && a.shape(0) == n)
                               : (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == columns);
  if (!ok) {
    throw InputError(name, 0,
                     columns == 0 ? fmt::format("must have shape ({},)", n)
                                  : fmt::format("must have shape ({}, {})", n, columns));
  }
}

// A vector moved into a numpy array that owns it: no copy.
py::array_t<double> ToNumpy(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, {sizeof(double)},
                             owned->data(), free_when_done);
}

// ------------------------------------------------------------------------------------------
// Worlds.

struct PyWorld {
  std::shared_ptr<const World> world;
};

PyWorld LoadWorld(const std::string& name_or_path, const std::optional<std::vector<double>>& start,
                  double resolution_m = 0.1, double max_voxels = 2e9) {
  std::optional<StartPose> s;
  if (start) {
    if (start->size() != 4) throw InputError("start", 0, "must be [x, y, z, yaw]");
    s = StartPose{Vec3((*start)[0], (*start)[1], (*start)[2]), (*start)[3]};
  }
  return PyWorld{
      std::make_shared<const World>(io::LoadWorldSpec(name_or_path, resolution_m, max_voxels, s))};
}

// A world argument: a World, or a built-in name or file to load with the configuration's map.
std::shared_ptr<const World> WorldArg(const py::object& world, const MissionConfig& config) {
  if (py::isinstance<PyWorld>(world)) return world.cast<PyWorld>().world;
  return LoadWorld(world.cast<std::string>(), std::nullopt, config.map.resolution_m,
                   config.map.max_voxels)
      .world;
}

py::array_t<double> Vec(const Vec3& v) { return ToNumpy({v.x(), v.y(), v.z()}); }

// ------------------------------------------------------------------------------------------
// Policies written in Python.

// What one run_mission call shares with the Python policies it flies: a Python error raised in
// one ends the mission and is raised again by run_mission.
struct RunContext {
  std::atomic<bool> interrupt{false};
  std::optional<py::error_already_set> error;
};
thread_local RunContext* g_run = nullptr;

class PythonPolicy final : public DetailedPolicy {
 public:
  PythonPolicy(std::string name, std::shared_ptr<py::function> f)
      : name_(std::move(name)), f_(std::move(f)) {}
  std::string name() const override { return name_; }

  std::optional<size_t> ChooseFrom(const std::vector<const Candidate*>& usable,
                                   const QuadState& uav) const override {
    const py::gil_scoped_acquire gil;
    try {
      py::list candidates;
      for (const Candidate* c : usable) {
        json j = CandidateJson(*c, /*with_budget=*/true, /*with_tour=*/false);
        // Usable candidates: a field that does not apply (no battery, no tour) is left out
        // rather than null.
        for (auto it = j.begin(); it != j.end();) it = it->is_null() ? j.erase(it) : std::next(it);
        candidates.append(ToPy(j));
      }
      const Mat3 R = uav.q_WB.toRotationMatrix();
      py::dict state;
      state["position"] = Vec(uav.p_WB);
      state["velocity"] = Vec(uav.v_WB_W);
      state["yaw"] = std::atan2(R(1, 0), R(0, 0));
      state["rotor_speeds_radps"] =
          ToNumpy({uav.omega_radps[0], uav.omega_radps[1], uav.omega_radps[2], uav.omega_radps[3]});
      const py::object r = (*f_)(candidates, state);
      if (r.is_none()) return std::nullopt;
      const auto k = r.cast<long long>();
      if (k < 0 || k >= static_cast<long long>(usable.size())) {
        throw py::value_error(
            fmt::format("policy '{}' returned {}; an index into the {} "
                        "candidates given is in [0, {})",
                        name_, k, usable.size(), usable.size()));
      }
      return static_cast<size_t>(k);
    } catch (py::error_already_set& e) {
      Abort(std::move(e));
    } catch (const py::cast_error&) {
      try {
        throw py::type_error(fmt::format("policy '{}' must return an int index", name_));
      } catch (py::error_already_set& e) {
        Abort(std::move(e));
      }
    }
    return std::nullopt;
  }

 private:
  // A Python exception of that type, raised as the policy's own would be.
  void Fail(PyObject* type, const std::string& message) const {
    PyErr_SetString(type, message.c_str());
    Abort(py::error_already_set());
  }
  // Outside run_mission (a decide call) the error goes straight up; inside, the mission ends.
  void Abort(py::error_already_set&& e) const {
    if (g_run == nullptr) throw std::move(e);
    if (!g_run->error) g_run->error.emplace(std::move(e));
    g_run->interrupt = true;
  }

  std::string name_;
  std::shared_ptr<py::function> f_;
};

std::string RegisterPython(const std::string& name, const py::function& f) {
  auto shared = std::shared_ptr<py::function>(new py::function(f), [](py::function* p) {
    const py::gil_scoped_acquire gil;  // freed from whichever thread drops the last copy
    delete p;
  });
  RegisterPolicy(name, "a Python callable", [name, shared]() -> std::unique_ptr<SelectionPolicy> {
    return std::make_unique<PythonPolicy>(name, shared);
  });
  return name;
}

// A policy argument: a registered name, or a callable (registered under its __name__).
std::string PolicyArg(const py::object& policy) {
  if (py::isinstance<py::str>(policy)) return policy.cast<std::string>();
  if (!PyCallable_Check(policy.ptr())) {
    throw InputError("policy", 0, "must be a policy's name or a callable f(candidates, state)");
  }
  const std::string name = py::hasattr(policy, "__name__")
                               ? policy.attr("__name__").cast<std::string>()
                               : std::string("python");
  return RegisterPython(name == "<lambda>" ? "python" : name, policy.cast<py::function>());
}

// ------------------------------------------------------------------------------------------
// Runs.

py::dict TimelineArrays(const MissionResult& r) {
  std::vector<double> t, x, y, z, yaw, vx, vy, vz, power, energy, explored, soc;
  std::vector<double> voltage, current, soc_charge, wind_x, wind_y, wind_z, airspeed, mass;
  std::vector<double> model_power;
  for (const TimelineRow& row : r.timeline) {
    mass.push_back(row.mass_kg), model_power.push_back(row.model_power_w);
    wind_x.push_back(row.wind_W.x()), wind_y.push_back(row.wind_W.y());
    wind_z.push_back(row.wind_W.z()), airspeed.push_back(row.airspeed_mps);
    voltage.push_back(row.voltage_v), current.push_back(row.current_a);
    soc_charge.push_back(row.soc_charge);
    t.push_back(row.t_s), x.push_back(row.p_W.x()), y.push_back(row.p_W.y());
    z.push_back(row.p_W.z()), yaw.push_back(row.yaw_rad), vx.push_back(row.v_W.x());
    vy.push_back(row.v_W.y()), vz.push_back(row.v_W.z()), power.push_back(row.power_w);
    energy.push_back(row.energy_j), explored.push_back(row.explored_fraction);
    soc.push_back(row.soc);
  }
  py::dict d;
  d["t"] = ToNumpy(std::move(t)), d["x"] = ToNumpy(std::move(x)), d["y"] = ToNumpy(std::move(y));
  d["z"] = ToNumpy(std::move(z)), d["yaw"] = ToNumpy(std::move(yaw));
  d["vx"] = ToNumpy(std::move(vx)), d["vy"] = ToNumpy(std::move(vy));
  d["vz"] = ToNumpy(std::move(vz)), d["power_w"] = ToNumpy(std::move(power));
  d["energy_j"] = ToNumpy(std::move(energy));
  d["explored_fraction"] = ToNumpy(std::move(explored));
  if (r.battery.enabled) d["soc"] = ToNumpy(std::move(soc));
  if (r.pack.enabled) {
    d["voltage"] = ToNumpy(std::move(voltage)), d["current"] = ToNumpy(std::move(current));
    d["soc_charge"] = ToNumpy(std::move(soc_charge));
  }
  if (r.wind) {
    d["wind_x"] = ToNumpy(std::move(wind_x)), d["wind_y"] = ToNumpy(std::move(wind_y));
    d["wind_z"] = ToNumpy(std::move(wind_z)), d["airspeed"] = ToNumpy(std::move(airspeed));
  }
  if (r.payload_events) d["mass_kg"] = ToNumpy(std::move(mass));
  if (r.model_power) d["model_power_w"] = ToNumpy(std::move(model_power));
  return d;
}

// The flag a SIGINT sets while a step runs with the GIL released (null otherwise).
std::atomic<std::atomic<bool>*> g_sigint_flag{nullptr};
std::atomic<bool> g_sigint_seen{false};
static_assert(std::atomic<std::atomic<bool>*>::is_always_lock_free &&
              std::atomic<bool>::is_always_lock_free);  // so the handler may touch them
extern "C" void SetInterruptFlag(int) {
  g_sigint_seen = true;
  if (std::atomic<bool>* f = g_sigint_flag.load()) f->store(true);
}

// For one step from Python's main thread: a SIGINT sets the mission's interrupt flag at once,
// which the planners' searches poll (PlanControl), instead of waiting for Python's handler to
// run between decisions; Python's own handler is back afterwards, and a SIGINT seen is raised
// as KeyboardInterrupt. Elsewhere (another thread, where Python never runs signal handlers, or
// under a SIGINT handler of the user's) it does nothing.
class SigintToInterrupt {
 public:
  explicit SigintToInterrupt(std::atomic<bool>* flag) {
    const py::module_ threading = py::module_::import("threading");
    const py::module_ signal = py::module_::import("signal");
    // Only over Python's default handler: one of the user's own keeps the signal.
    active_ = threading.attr("current_thread")().is(threading.attr("main_thread")()) &&
              signal.attr("getsignal")(SIGINT).is(signal.attr("default_int_handler"));
    if (!active_) return;
    g_sigint_seen = false;
    g_sigint_flag = flag;
    struct sigaction sa {};
    sa.sa_handler = &SetInterruptFlag;
    sigemptyset(&sa.sa_mask);
    active_ = ::sigaction(SIGINT, &sa, &previous_) == 0;
    if (!active_) g_sigint_flag = nullptr;
  }
  ~SigintToInterrupt() {
    if (!active_) return;
    ::sigaction(SIGINT, &previous_, nullptr);
    g_sigint_flag = nullptr;
  }
  SigintToInterrupt(const SigintToInterrupt&) = delete;
  SigintToInterrupt& operator=(const SigintToInterrupt&) = delete;
  /// A SIGINT arrived during the step.
  bool seen() const { return active_ && g_sigint_seen; }

 private:
  bool active_{false};
  struct sigaction previous_ {};
};

// fly(ctx) with the GIL released: a Python policy's error (ctx.error, which also sets
// ctx.interrupt so that the flight ends) is raised here; a Ctrl-C reaches the flight at once
// through ctx.interrupt (SigintToInterrupt) and is raised as KeyboardInterrupt. Off the main
// thread, fly must check for a pending signal itself (CheckSignals).
template <typename Fly>
void FlyFromPython(Fly&& fly) {
  RunContext ctx;
  bool sigint = false;
  {
    const SigintToInterrupt to_flag(&ctx.interrupt);
    RunContext* const outer = g_run;
    g_run = &ctx;
    const py::gil_scoped_release release;
    try {
      fly(ctx);
    } catch (...) {
      g_run = outer;
      throw;
    }
    g_run = outer;
    sigint = to_flag.seen();
  }
  if (ctx.error) throw std::move(*ctx.error);
  if (sigint) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
}

// With the GIL taken for a moment: a pending signal (KeyboardInterrupt) ends the flight.
void CheckSignals(RunContext& ctx) {
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    ctx.error.emplace();  // holds the KeyboardInterrupt just raised
    ctx.interrupt = true;
  }
}

// Mission::Step from Python, a pending signal seen about once a simulated second.
StepEvent StepFromPython(const Mission& mission, MissionState& st, const StepUntil& until) {
  StepEvent event = StepEvent::kEnd;
  FlyFromPython([&](RunContext& ctx) {
    event = mission.Step(st, until, &ctx.interrupt,
                         [&](double, double, double, double) { CheckSignals(ctx); });
  });
  return event;
}

py::dict RunMission(const py::object& world_arg, const py::object& policy_arg, std::uint64_t seed,
                    const py::object& config_arg, const py::object& out) {
  const std::string policy = PolicyArg(policy_arg);
  const MissionConfig config = MakeConfig(config_arg, policy, seed, false);
  const std::shared_ptr<const World> world = WorldArg(world_arg, config);
  const Mission mission(*world, config);
  MissionState st = mission.NewState();
  StepFromPython(mission, st, StepUntil{});
  const MissionResult r = mission.Finish(st);
  if (!out.is_none()) {
    const std::filesystem::path dir(out.cast<std::string>());
    WriteRunFiles(dir, config, *st.map, r);
    WriteFileAtomically(dir / "summary.json", SummaryJson(world->name(), config, r));
  }
  py::dict summary = ToPy(json::parse(SummaryJson(world->name(), config, r)));
  summary["timeline"] = TimelineArrays(r);
  return summary;
}

// ------------------------------------------------------------------------------------------
// A mission stepped from Python: the Mission's const parts shared by copies, the state each
// copy's own.

const char* EventName(StepEvent e) { return NameIn(kStepEvents, e, "end"); }

class PyMission {
 public:
  PyMission(const py::object& world_arg, const py::object& policy_arg, std::uint64_t seed,
            const py::object& config_arg)
      : config_(MakeConfig(config_arg, PolicyArg(policy_arg), seed, false)),
        world_(WorldArg(world_arg, config_)),
        mission_(std::make_shared<const Mission>(*world_, config_)),
        st_(std::make_shared<MissionState>(mission_->NewState())) {}

  // To the next event (dt_s None) or by dt_s of mission time; the event's name.
  std::string Step(const std::optional<double>& dt_s) {
    if (dt_s && !(std::isfinite(*dt_s) && *dt_s > 0.0)) {
      throw InputError("dt_s", 0, "must be a finite time > 0, s");
    }
    if (result_) return EventName(StepEvent::kEnd);
    StepUntil until;
    if (dt_s) {
      until.t_s = st_->sim.time_s() + *dt_s;
    } else {
      until.to_event = true;
    }
    const StepEvent event = StepFromPython(*mission_, *st_, until);
    return EventName(event);
  }

  py::dict State() const {
    const MissionState& st = *st_;
    const QuadState& s = st.sim.state();
    const Mat3 R = s.q_WB.toRotationMatrix();
    py::dict d;
    d["t"] = st.sim.time_s();
    d["position"] = Vec(s.p_WB);
    d["velocity"] = Vec(s.v_WB_W);
    d["yaw"] = std::atan2(R(1, 0), R(0, 0));
    d["soc"] = config_.battery.enabled ? py::object(py::float_(st.battery.soc)) : py::none();
    d["explored_fraction"] = ExploredFraction(*st.map);
    d["energy_j"] = st.sim.energy_exact_j();
    d["decisions"] = st.out.decisions;
    d["termination"] = st.end ? py::object(py::str(ToString(*st.end))) : py::none();
    return d;
  }

  // The map over the grid, [i, j, k] from the bounds' minimum corner: -1 unknown, 0 free,
  // 1 occupied.
  py::array_t<std::int8_t> Map() const {
    const GridGeometry& g = st_->map->geometry();
    const Index3 n = g.dims();
    py::array_t<std::int8_t> a({static_cast<py::ssize_t>(n.x()), static_cast<py::ssize_t>(n.y()),
                                static_cast<py::ssize_t>(n.z())},
                               {static_cast<py::ssize_t>(1), static_cast<py::ssize_t>(n.x()),
                                static_cast<py::ssize_t>(n.x()) * static_cast<py::ssize_t>(n.y())});
    std::int8_t* out = a.mutable_data();
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const VoxelState v = st_->map->State(i);
      out[i] = v == VoxelState::kUnknown ? -1 : v == VoxelState::kOccupied ? 1 : 0;
    }
    return a;
  }

  // Frontier voxel centres, N x 3 (m, world frame).
  py::array_t<double> Frontiers() const {
    const GridGeometry& g = st_->map->geometry();
    std::vector<double> xyz;
    for (std::int64_t i : st_->frontiers->voxels()) {
      const Vec3 c = g.Center(i);
      xyz.insert(xyz.end(), {c.x(), c.y(), c.z()});
    }
    const auto rows = static_cast<py::ssize_t>(xyz.size() / 3);
    return ToNumpy(std::move(xyz)).reshape({rows, static_cast<py::ssize_t>(3)});
  }

  // The last decision's candidates, as decide's JSON gives them (empty before any decision).
  py::list Candidates() const {
    py::list out;
    if (!st_->last_decision) return out;
    const Decision& d = *st_->last_decision;
    for (const Candidate& c : d.candidates) {
      out.append(ToPy(CandidateJson(c, config_.battery.enabled, d.tour.has_value())));
    }
    return out;
  }

  // The state flown on by the parts of another policy.
  void SetPolicy(const py::object& policy_arg) {
    MissionConfig c = config_;
    c.policy = PolicyArg(policy_arg);
    auto mission = std::make_shared<const Mission>(*world_, c);
    config_ = c;
    mission_ = std::move(mission);
  }

  PyMission Copy() const {
    PyMission copy(*this);
    copy.st_ = std::make_shared<MissionState>(*st_);
    return copy;
  }

  // The summary dict with 'timeline', as run_mission returns it (the mission must have ended).
  py::dict Result() {
    if (!result_) {
      if (!Mission::Done(*st_)) {
        throw InputError("result", 0, "the mission has not ended: step it to the end first");
      }
      result_ = std::make_shared<const MissionResult>(mission_->Finish(*st_));
    }
    py::dict summary = ToPy(json::parse(SummaryJson(world_->name(), config_, *result_)));
    summary["timeline"] = TimelineArrays(*result_);
    return summary;
  }

 private:
  MissionConfig config_;
  std::shared_ptr<const World> world_;
  std::shared_ptr<const Mission> mission_;
  std::shared_ptr<MissionState> st_;
  std::shared_ptr<const MissionResult> result_;
};

// A team stepped from Python (eaae/mission/team.hpp).
class PyTeam {
 public:
  PyTeam(const py::object& world_arg, const py::object& policy_arg, std::uint64_t seed,
         const py::object& config_arg, const std::optional<int>& uavs)
      : config_(TeamConfig(config_arg, PolicyArg(policy_arg), seed, uavs)),
        world_(WorldArg(world_arg, config_)),
        team_(std::make_shared<const Team>(*world_, config_)),
        st_(std::make_shared<TeamState>(team_->NewState())) {}

  // By dt_s of mission time (None: to the end); 'end' once every UAV's mission has ended, else
  // 'time'. In slices of a second, so that Ctrl-C is seen.
  std::string Step(const std::optional<double>& dt_s) {
    if (dt_s && !(std::isfinite(*dt_s) && *dt_s > 0.0)) {
      throw InputError("dt_s", 0, "must be a finite time > 0, s");
    }
    const double until = dt_s ? st_->t_s + *dt_s : std::numeric_limits<double>::infinity();
    FlyFromPython([&](RunContext& ctx) {
      while (!Team::Done(*st_) && st_->t_s + 1e-9 < until) {
        team_->Step(*st_, std::min(until, st_->t_s + kSlice_s), &ctx.interrupt);
        if (Team::Done(*st_)) break;
        CheckSignals(ctx);
        // Stopped: every UAV's mission ends interrupted.
        if (ctx.interrupt)
          team_->Step(*st_, std::numeric_limits<double>::infinity(), &ctx.interrupt);
      }
    });
    return Team::Done(*st_) ? "end" : "time";
  }

  // Per UAV: t, position, velocity, soc, explored_fraction, energy_j, decisions, termination.
  py::list States() const {
    py::list out;
    for (const MissionState& st : st_->uavs) {
      const QuadState& s = st.sim.state();
      py::dict d;
      d["t"] = st.sim.time_s();
      d["position"] = Vec(s.p_WB);
      d["velocity"] = Vec(s.v_WB_W);
      d["soc"] = config_.battery.enabled ? py::object(py::float_(st.battery.soc)) : py::none();
      d["explored_fraction"] =
          static_cast<double>(st.known_voxels) / static_cast<double>(st.map->geometry().size());
      d["energy_j"] = st.sim.energy_exact_j();
      d["decisions"] = st.out.decisions;
      d["termination"] = st.end ? py::object(py::str(ToString(*st.end))) : py::none();
      out.append(d);
    }
    return out;
  }

  // The team's summary dict, with 'uav_results': each UAV's summary dict and 'timeline'.
  py::dict Result() {
    if (!result_) {
      if (!Team::Done(*st_)) {
        throw InputError("result", 0, "the team has not ended: step it to the end first");
      }
      result_ = std::make_shared<const TeamResult>(team_->Finish(*st_));
    }
    py::dict summary = ToPy(
        json::parse(TeamSummaryJson(TeamSummaryOf(world_->name(), config_, *team_, *result_))));
    py::list uavs;
    for (int k = 0; k < team_->size(); ++k) {
      const MissionResult& r = result_->uavs[static_cast<size_t>(k)];
      py::dict u = ToPy(json::parse(SummaryJson(world_->name(), team_->uav(k).config(), r)));
      u["timeline"] = TimelineArrays(r);
      uavs.append(u);
    }
    summary["uav_results"] = uavs;
    return summary;
  }

 private:
  static constexpr double kSlice_s = 1.0;
  static MissionConfig TeamConfig(const py::object& config, const std::string& policy,
                                  std::uint64_t seed, const std::optional<int>& uavs) {
    MissionConfig c = MakeConfig(config, policy, seed, false);
    if (uavs) {
      c.mission.uavs = *uavs;
      try {
        c.Finalize();
      } catch (const ParameterError& e) {
        throw InputError("uavs", 0, e.what());
      }
    }
    return c;
  }
  MissionConfig config_;
  std::shared_ptr<const World> world_;
  std::shared_ptr<const Team> team_;
  std::shared_ptr<TeamState> st_;
  std::shared_ptr<const TeamResult> result_;
};

py::dict ColumnsOf(const std::filesystem::path& csv) {
  NumericCsv c = ReadNumericCsv(csv);
  py::dict d;
  for (size_t k = 0; k < c.names.size(); ++k) {
    d[py::str(c.names[k])] = ToNumpy(std::move(c.columns[k]));
  }
  return d;
}

py::dict ReadRun(const std::string& dir_text) {
  const std::filesystem::path dir(dir_text);
  const std::filesystem::path summary = dir / "summary.json";
  if (!std::filesystem::is_regular_file(summary)) {
    throw InputError(summary.string(), 0, "missing (is this a run folder written by eaae run?)");
  }
  py::dict run;
  try {
    run["summary"] = ToPy(json::parse(io::ReadTextFile(summary.string())));
  } catch (const json::parse_error& e) {
    throw InputError(summary.string(), 0, fmt::format("not JSON: {}", e.what()));
  }
  for (const char* name : {"timeline", "goals", "voxels"}) {
    const std::filesystem::path csv = dir / (std::string(name) + ".csv");
    run[name] = std::filesystem::is_regular_file(csv) ? py::object(ColumnsOf(csv)) : py::none();
  }
  // decisions.json as summary.json: a damaged file is the InputError naming it, not a bare
  // parse_error. Its nulls ("chosen" where no candidate was usable) become None.
  const std::filesystem::path decisions = dir / "decisions.json";
  run["decisions"] = py::none();
  if (std::filesystem::is_regular_file(decisions)) {
    try {
      run["decisions"] = ToPy(json::parse(io::ReadTextFile(decisions.string())));
    } catch (const json::parse_error& e) {
      throw InputError(decisions.string(), 0, fmt::format("not JSON: {}", e.what()));
    }
  }
  // A run.mcap (the folder's, or a team's with this UAV's namespace) stands in for the
  // timeline, decisions and voxels the folder does not have.
  const bool no_timeline = run["timeline"].is_none(), no_decisions = run["decisions"].is_none(),
             no_voxels = run["voxels"].is_none();
  if (no_timeline || no_decisions || no_voxels) {
    if (const auto found = FindRunMcap(dir)) {
      McapRun m = ParseRunMcap(io::ReadTextFile(found->first.string(), std::size_t{1} << 30),
                               found->first.string(), found->second);
      if (no_timeline) {
        py::dict d;
        for (size_t k = 0; k < m.timeline.names.size(); ++k) {
          d[py::str(m.timeline.names[k])] = ToNumpy(std::move(m.timeline.columns[k]));
        }
        run["timeline"] = d;
      }
      if (no_decisions) run["decisions"] = ToPy(m.decisions);
      if (no_voxels) {
        py::dict d;
        for (size_t k = 0; k < m.voxels.names.size(); ++k) {
          d[py::str(m.voxels.names[k])] = ToNumpy(std::move(m.voxels.columns[k]));
        }
        run["voxels"] = d;
      }
    }
  }
  const std::filesystem::path config = dir / "config.yaml";
  run["config_yaml"] = std::filesystem::is_regular_file(config)
                           ? py::object(py::str(io::ReadTextFile(config.string())))
                           : py::none();
  return run;
}

}  // namespace
}  // namespace eaae::python

PYBIND11_MODULE(eaae, m) {
  using namespace eaae;
  using namespace eaae::python;
  m.doc() =
      "eaae: energy-aware exploration of unknown 3D spaces by battery-powered quadrotors. Worlds, "
      "energy prediction, decisions and whole missions, with selection policies in Python.";
  m.attr("__version__") = eaae::Version();

  // Errors: the CLI's messages (it prints them after "eaae: "), as ValueError subclasses.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<ParameterError> parameter_error(m, "ParameterError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const ParameterError& e) {
      parameter_error(e.what());
    }
  });

  py::class_<PyWorld>(m, "World", "A ground-truth world: the volume to explore and its obstacles.")
      .def_property_readonly("name", [](const PyWorld& w) { return w.world->name(); })
      .def_property_readonly(
          "bounds",
          [](const PyWorld& w) {
            return py::make_tuple(Vec(w.world->bounds().min_W), Vec(w.world->bounds().max_W));
          },
          "(min, max) corners, m")
      .def_property_readonly(
          "start",
          [](const PyWorld& w) {
            return py::make_tuple(Vec(w.world->start_p_W()), w.world->start_yaw_rad());
          },
          "(position m, yaw rad)")
      .def_property_readonly("obstacle_count",
                             [](const PyWorld& w) { return w.world->ObstacleCount(); })
      .def_property_readonly("triangle_count",
                             [](const PyWorld& w) { return w.world->TriangleCount(); })
      .def(
          "raycast",
          [](const PyWorld& w, const std::array<double, 3>& o, const std::array<double, 3>& d,
             double max_range_m) -> std::optional<double> {
            const Vec3 dir = Vec3(d[0], d[1], d[2]).normalized();
            return w.world->Raycast(Vec3(o[0], o[1], o[2]), dir, max_range_m);
          },
          py::arg("origin"), py::arg("direction"), py::arg("max_range_m") = 10.0,
          "Distance to the first obstacle along the direction, m; None beyond max_range_m.")
      .def(
          "distance",
          [](const PyWorld& w, const std::array<double, 3>& p, double max_m) {
            return w.world->Distance(Vec3(p[0], p[1], p[2]), max_m);
          },
          py::arg("point"), py::arg("max_m") = 10.0,
          "Distance to the nearest obstacle surface, capped at max_m.")
      .def("__repr__", [](const PyWorld& w) {
        return fmt::format("<eaae.World '{}' {} obstacles, {} triangles>", w.world->name(),
                           w.world->ObstacleCount(), w.world->TriangleCount());
      });

  m.def(
      "load_world",
      [](const std::string& world, const std::optional<std::vector<double>>& start) {
        return LoadWorld(world, start);
      },
      py::arg("world"), py::arg("start") = py::none(),
      "A built-in world by name, a world YAML file or a Gazebo SDF world; start [x, y, z, yaw] "
      "replaces the file's.");

  m.def(
      "predict_energy",
      [](const Doubles& t, const Doubles& position, const Doubles& velocity,
         const Doubles& acceleration, const Doubles& yaw, const py::object& quadrotor,
         double physics_hz, const py::object& config_arg) {
        const py::ssize_t n = t.ndim() == 1 ? t.shape(0) : -1;
        CheckShape(t, "t", n, 0);
        CheckShape(position, "position", n, 3);
        CheckShape(velocity, "velocity", n, 3);
        CheckShape(acceleration, "acceleration", n, 3);
        CheckShape(yaw, "yaw", n, 0);
        if (!quadrotor.is_none() && !config_arg.is_none()) {
          throw InputError("config", 0, "give a quadrotor or a config, not both");
        }
        const std::optional<MissionConfig> config =
            config_arg.is_none() ? std::nullopt
                                 : std::optional<MissionConfig>(
                                       MakeConfig(config_arg, std::nullopt, std::nullopt, false));
        const QuadrotorParams quad = config ? config->quad
                                     : quadrotor.is_none()
                                         ? QuadrotorParams{}
                                         : io::LoadQuadrotorYaml(quadrotor.cast<std::string>());
        std::vector<TrajectorySample> samples(static_cast<size_t>(n));
        const auto T = t.unchecked<1>(), Y = yaw.unchecked<1>();
        const auto P = position.unchecked<2>(), V = velocity.unchecked<2>(),
                   A = acceleration.unchecked<2>();
        for (py::ssize_t i = 0; i < n; ++i) {
          TrajectorySample& s = samples[static_cast<size_t>(i)];
          s.t_s = T(i);
          s.p_W = Vec3(P(i, 0), P(i, 1), P(i, 2));
          s.v_W = Vec3(V(i, 0), V(i, 1), V(i, 2));
          s.a_W = Vec3(A(i, 0), A(i, 1), A(i, 2));
          s.yaw_rad = Y(i);
        }
        EnergyEstimate e;
        std::optional<PlantFlight> plant;
        {
          const py::gil_scoped_release release;
          try {
            e = PredictEnergy(quad, samples, physics_hz);
            if (config) plant = FlyInPlant(quad, config->plant, config->seed, samples, physics_hz);
          } catch (const ParameterError& err) {
            throw InputError("trajectory", 0, err.what());
          }
        }
        json j = EnergyJson(e);
        if (plant) j["plant"] = PlantFlightJson(*plant, e);
        return ToPy(j);
      },
      py::arg("t"), py::arg("position"), py::arg("velocity"), py::arg("acceleration"),
      py::arg("yaw"), py::arg("quadrotor") = py::none(), py::arg("physics_hz") = 1000.0,
      py::arg("config") = py::none(),
      "The energy of a trajectory flown offline by the quadrotor model and its controller, as "
      "`eaae energy --json`: t (n,) s, position, velocity, acceleration (n, 3) in the world frame, "
      "yaw (n,) rad; quadrotor: a quadrotor YAML file (default the built-in reference); config: "
      "a config dict instead, whose quadrotor is the model and whose plant the trajectory is "
      "flown in too (`plant` in the result, as `eaae energy --config`).");

  m.def(
      "decide",
      [](const py::object& world_arg, const std::optional<std::vector<double>>& pose,
         const py::object& policy_arg, std::uint64_t seed, const py::object& config_arg,
         const std::optional<double>& soc) {
        const std::string policy = PolicyArg(policy_arg);
        const MissionConfig config = MakeConfig(config_arg, policy, seed, soc.has_value());
        const std::shared_ptr<const World> world = WorldArg(world_arg, config);
        DecideRequest req;
        req.p_W = world->start_p_W();
        req.yaw_rad = world->start_yaw_rad();
        if (pose) {
          if (pose->size() != 4) throw InputError("pose", 0, "must be [x, y, z, yaw]");
          req.p_W = Vec3((*pose)[0], (*pose)[1], (*pose)[2]);
          req.yaw_rad = (*pose)[3];
        }
        req.policy = policy;
        req.seed = seed;
        req.soc = soc.value_or(1.0);
        if (req.soc < 0.0 || req.soc > 1.0) throw InputError("soc", 0, "must be in [0, 1]");
        DecideOutcome out;
        {
          const py::gil_scoped_release release;
          out = DecideAtPose(*world, config, req);
        }
        return ToPy(out.json);
      },
      py::arg("world"), py::arg("pose") = py::none(), py::arg("policy") = "eaae",
      py::arg("seed") = 1, py::arg("config") = py::none(), py::arg("soc") = py::none(),
      "One decision cycle after a full yaw sweep at pose [x, y, z, yaw] (default the world's "
      "start), as `eaae decide --json`; soc checks the candidates against the battery.");

  m.def("run_mission", &RunMission, py::arg("world"), py::arg("policy") = "eaae",
        py::arg("seed") = 1, py::arg("config") = py::none(), py::arg("out") = py::none(),
        "Fly a whole mission; returns summary.json's fields as a dict, with 'timeline' (a dict "
        "of numpy arrays: t, x, y, z, yaw, vx, vy, vz, power_w, energy_j, explored_fraction[, "
        "soc]). policy: a registered name or a callable f(candidates, state) returning an index "
        "into candidates (those usable, as decide's dicts). config: a dict of sections as "
        "--config holds. out: a folder to write as `eaae run` does. The GIL is released while it "
        "flies; Ctrl-C ends it (KeyboardInterrupt).");

  py::class_<PyMission>(m, "Mission",
                        "A mission stepped from Python: its state held here, copied by copy().")
      .def(py::init<const py::object&, const py::object&, std::uint64_t, const py::object&>(),
           py::arg("world"), py::arg("policy") = "eaae", py::arg("seed") = 1,
           py::arg("config") = py::none(),
           "As run_mission's arguments; the UAV hovers at the world's start, nothing flown yet.")
      .def("step", &PyMission::Step, py::arg("dt_s") = py::none(),
           "Fly to the next event (a decision, a goal ended, a landing, the end), or by dt_s of "
           "mission time; returns the event: 'decision', 'goal_ended', 'landed', 'end' or "
           "'time'. The GIL is released; Ctrl-C ends the mission (KeyboardInterrupt).")
      .def_property_readonly("state", &PyMission::State,
                             "t, position, velocity, yaw, soc (None without the battery), "
                             "explored_fraction, energy_j, decisions, termination (None while "
                             "the mission goes on).")
      .def("map", &PyMission::Map,
           "The UAV's map as an int8 array [i, j, k] over the grid from the bounds' minimum "
           "corner: -1 unknown, 0 free, 1 occupied.")
      .def("frontiers", &PyMission::Frontiers, "Frontier voxel centres, an N x 3 array, m.")
      .def("candidates", &PyMission::Candidates,
           "The last decision's candidates as decide's dicts ([] before the first).")
      .def("set_policy", &PyMission::SetPolicy, py::arg("policy"),
           "Decide on with another policy: a registered name or a callable.")
      .def("copy", &PyMission::Copy, "An independent mission from this state.")
      .def("result", &PyMission::Result,
           "The summary dict with 'timeline', as run_mission returns it, once the mission "
           "ended.");

  py::class_<PyTeam>(m, "Team",
                     "A team of UAVs (mission.uavs) stepped from Python: each its own map, "
                     "battery and home, sharing what they see over the link model.")
      .def(py::init<const py::object&, const py::object&, std::uint64_t, const py::object&,
                    const std::optional<int>&>(),
           py::arg("world"), py::arg("policy") = "eaae", py::arg("seed") = 1,
           py::arg("config") = py::none(), py::arg("uavs") = py::none(),
           "As Mission's arguments; uavs overrides the config's mission.uavs.")
      .def("step", &PyTeam::Step, py::arg("dt_s") = py::none(),
           "Fly every UAV by dt_s of mission time (None: to the end); returns 'end' once every "
           "UAV's mission has ended, else 'time'. The GIL is released; Ctrl-C ends the team "
           "(KeyboardInterrupt).")
      .def_property_readonly("states", &PyTeam::States,
                             "Per UAV: t, position, velocity, soc, explored_fraction (its map's), "
                             "energy_j, decisions, termination (None while it flies).")
      .def("result", &PyTeam::Result,
           "The team's summary dict (as summary.json) with 'uav_results' (each UAV's summary "
           "with 'timeline'), once every UAV's mission ended.");

  m.def("register_policy", &RegisterPython, py::arg("name"), py::arg("policy"),
        "Register a callable f(candidates, state) -> index as a policy by name (for run_mission, "
        "decide and configs); returns the name.");
  m.def("policies", &PolicyNames, "Every policy's name, built-in ones first.");
  m.def("read_run", &ReadRun, py::arg("dir"),
        "A run folder: summary (dict), timeline, goals and voxels (dicts of numpy arrays), "
        "decisions (list), config_yaml (text). Without timeline.csv, decisions.json or "
        "voxels.csv, the folder's run.mcap (or its team's) stands in for them.");
  m.def(
      "write_replay", [](const std::string& dir) { return WriteReplayPage(dir).page.string(); },
      py::arg("dir"), "Write DIR/replay.html (as `eaae view DIR`); returns its path.");

  // Python callables held by the registry are released before the interpreter finalizes.
  py::module_::import("atexit").attr("register")(
      py::cpp_function([]() { ClearRegisteredPolicies(); }));
}
