// assimp reads COLLADA, and past its checks it can allocate gigabytes or loop for minutes on a
// small hostile file. So it runs in a child process: an address-space limit, a CPU-time limit,
// and a parent that watches the child's resident memory and a wall-clock deadline and kills it
// past either; the triangles come back over a pipe and are checked again.
#include "mesh_assimp.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>

#include "eaae/core/error.hpp"

// Set when the sanitizers are linked in: a fuzzer's death callback must not run in the child.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace eaae::io {
namespace {

using Clock = std::chrono::steady_clock;

constexpr char kMeshTag = 'M';
constexpr char kErrorTag = 'E';
constexpr std::uint32_t kMaxMessageBytes = 400;  // of the child's error message
constexpr int kWatchPeriodMs = 20;               // how often the parent looks at the child
constexpr useconds_t kReapPeriodUs = 1000;       // its output closed, the child is exiting
constexpr double kCpuLimitSlackS = 1.0;          // the child's CPU limit past the deadline
constexpr std::uint64_t kBytesPerMb = 1 << 20;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "vertices go over the pipe as they are");
static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int), "triangles go over the pipe as they are");

std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

void Collect(const aiScene& scene, const std::string& path, TriangleMesh* out) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    if ((mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    const auto base = static_cast<int>(out->vertices_W.size());
    if (mesh.mNumVertices > kMaxMeshVertices - out->vertices_W.size()) {
      throw InputError(path, 0, fmt::format("holds more than {} vertices", kMaxMeshVertices));
    }
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& v = mesh.mVertices[i];
      const Vec3 p(v.x, v.y, v.z);
      if (!p.allFinite()) {
        throw InputError(
            path, 0,
            fmt::format("mesh {} vertex {} is not finite ({}, {}, {})", m, i, p.x(), p.y(), p.z()));
      }
      out->vertices_W.push_back(p);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by a mixed mesh
      Eigen::Vector3i t;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          throw InputError(path, 0,
                           fmt::format("mesh {} face {} indexes vertex {} of {}", m, f,
                                       face.mIndices[k], mesh.mNumVertices));
        }
        t[k] = base + static_cast<int>(face.mIndices[k]);
      }
      if (out->triangles.size() >= kMaxWorldTriangles) {
        throw InputError(path, 0, fmt::format("holds more than {} triangles", kMaxWorldTriangles));
      }
      out->triangles.push_back(t);
    }
  }
}

bool WriteAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

void SendError(int fd, const std::string& message) {
  const std::string m = OneLine(message).substr(0, kMaxMessageBytes);
  const auto n = static_cast<std::uint32_t>(m.size());
  (void)(WriteAll(fd, &kErrorTag, 1) && WriteAll(fd, &n, sizeof n) && WriteAll(fd, m.data(), n));
}

// The address space this process has mapped (with the sanitizers: their shadow reservations).
std::uint64_t MappedBytes() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t pages = 0;
  in >> pages;
  return pages * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

std::uint64_t ResidentBytes(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/statm", pid));
  std::uint64_t size = 0, resident = 0;
  in >> size >> resident;
  return resident * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

void Limit(int resource, std::uint64_t value) {
  rlimit r{};
  if (::getrlimit(resource, &r) != 0) return;
  const rlim_t v = r.rlim_max == RLIM_INFINITY ? static_cast<rlim_t>(value)
                                               : std::min<rlim_t>(r.rlim_max, value);
  r.rlim_cur = v;
  (void)::setrlimit(resource, &r);
}

[[noreturn]] void RunChild(const std::string& path, const ImporterLimits& limits,
                           std::uint64_t mapped_bytes, int fd) {
  // Gone with the parent; crashes end this process, not a handler it inherited (a fuzzer's).
  (void)::prctl(PR_SET_PDEATHSIG, SIGKILL);
  for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGILL, SIGFPE, SIGALRM, SIGXCPU, SIGINT, SIGTERM,
                  SIGUSR1, SIGUSR2, SIGPIPE}) {
    std::signal(sig, SIG_DFL);
  }
  if (__sanitizer_set_death_callback != nullptr) __sanitizer_set_death_callback(nullptr);
  // assimp's and a sanitizer's words would break the caller's one-line error.
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDERR_FILENO);
  Limit(RLIMIT_CORE, 0);
  Limit(RLIMIT_AS, mapped_bytes + limits.memory_bytes);
  Limit(RLIMIT_CPU, static_cast<std::uint64_t>(std::ceil(limits.deadline_s + kCpuLimitSlackS)));
  try {
    const TriangleMesh mesh = detail::ImportWithAssimp(path);
    const std::uint64_t counts[2] = {mesh.vertices_W.size(), mesh.triangles.size()};
    (void)(WriteAll(fd, &kMeshTag, 1) && WriteAll(fd, counts, sizeof counts) &&
           WriteAll(fd, mesh.vertices_W.data(), counts[0] * sizeof(Vec3)) &&
           WriteAll(fd, mesh.triangles.data(), counts[1] * sizeof(Eigen::Vector3i)));
  } catch (const InputError& e) {
    SendError(fd, e.message());
  } catch (const std::bad_alloc&) {
    SendError(fd,
              fmt::format("the importer ran out of its {} MB", limits.memory_bytes / kBytesPerMb));
  } catch (const std::exception& e) {
    SendError(fd, fmt::format("the importer failed: {}", e.what()));
  }
  // No atexit handler of the parent's (a leak check, a fuzzer's report) runs here.
  ::_exit(0);
}

// The parent's side: reads the child's answer within the limits, and kills it past one.
class Child {
 public:
  Child(const std::string& path, const ImporterLimits& limits, pid_t pid, int fd)
      : path_(path),
        limits_(limits),
        pid_(pid),
        fd_(fd),
        deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(limits.deadline_s))) {}
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      Reap();
    }
    ::close(fd_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // n bytes, or false at the end of the child's output.
  bool Read(void* data, std::size_t n) {
    char* p = static_cast<char*>(data);
    while (n > 0) {
      pollfd pfd{fd_, POLLIN, 0};
      const int ready = ::poll(&pfd, 1, kWatchPeriodMs);
      if (ready < 0 && errno != EINTR) Fail(fmt::format("poll: {}", std::strerror(errno)));
      Watch();
      if (ready <= 0) continue;
      const ssize_t r = ::read(fd_, p, n);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) Fail(fmt::format("reading from the importer: {}", std::strerror(errno)));
      if (r == 0) return false;
      p += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  }

  // How the child ended, once its output is done.
  std::string Ended() {
    while (Clock::now() < deadline_) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_ || (r < 0 && errno == ECHILD)) {
        pid_ = 0;
        if (r < 0) return "it ended";
        if (WIFSIGNALED(status)) return fmt::format("it was killed by signal {}", WTERMSIG(status));
        return fmt::format("it exited with status {}", WEXITSTATUS(status));
      }
      ::usleep(kReapPeriodUs);
    }
    Fail(fmt::format("the importer took longer than {} s and was stopped", limits_.deadline_s));
  }

  [[noreturn]] void Fail(const std::string& message) const { throw InputError(path_, 0, message); }

 private:
  void Watch() {
    const Clock::time_point now = Clock::now();
    if (now > deadline_) {
      Fail(fmt::format("the importer took longer than {} s and was stopped", limits_.deadline_s));
    }
    if (now < next_look_) return;
    next_look_ = now + std::chrono::milliseconds(kWatchPeriodMs);
    if (ResidentBytes(pid_) > limits_.memory_bytes) {
      Fail(fmt::format("the importer used more than {} MB and was stopped",
                       limits_.memory_bytes / kBytesPerMb));
    }
  }
  void Reap() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = 0;
  }

  const std::string& path_;
  const ImporterLimits& limits_;
  pid_t pid_;
  int fd_;
  Clock::time_point deadline_;
  Clock::time_point next_look_{};  ///< of the child's resident memory
};

}  // namespace

namespace detail {

TriangleMesh ImportWithAssimp(const std::string& path) {
  Assimp::Importer importer;
  // Points and lines are no obstacles; normals, materials and textures are not needed.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    const std::string error = OneLine(importer.GetErrorString());
    if (error == "std::bad_alloc") throw std::bad_alloc();
    throw InputError(path, 0, fmt::format("cannot read the mesh: {}", error.substr(0, 200)));
  }
  TriangleMesh mesh;
  mesh.source = path;
  Collect(*scene, path, &mesh);
  // Assimp turns COLLADA's up axis (Z_UP, as Gazebo's meshes are) to +y; the world is +z up.
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".dae") {
    const Mat3 y_up_to_z_up = Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitX()).toRotationMatrix();
    for (Vec3& v : mesh.vertices_W) v = y_up_to_z_up * v;
  }
  return mesh;
}

TriangleMesh ImportWithAssimpBounded(const std::string& path, const ImporterLimits& limits) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw InputError(path, 0, fmt::format("cannot start the importer: {}", std::strerror(errno)));
  }
  const std::uint64_t mapped = MappedBytes();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw InputError(path, 0, fmt::format("cannot start the importer: {}", std::strerror(e)));
  }
  if (pid == 0) {
    ::close(fds[0]);
    RunChild(path, limits, mapped, fds[1]);
  }
  ::close(fds[1]);
  Child child(path, limits, pid, fds[0]);
  char tag = 0;
  if (!child.Read(&tag, 1)) {
    child.Fail(fmt::format("the importer ended without an answer ({}; past its {} MB?)",
                           child.Ended(), limits.memory_bytes / kBytesPerMb));
  }
  auto truncated = [&] {
    child.Fail(fmt::format("the importer's answer is cut short ({})", child.Ended()));
  };
  if (tag == kErrorTag) {
    std::uint32_t n = 0;
    if (!child.Read(&n, sizeof n) || n > kMaxMessageBytes) truncated();
    std::string message(n, '\0');
    if (!child.Read(message.data(), n)) truncated();
    child.Fail(message);
  }
  std::uint64_t counts[2] = {0, 0};
  if (tag != kMeshTag || !child.Read(counts, sizeof counts)) truncated();
  if (counts[0] > kMaxMeshVertices || counts[1] > kMaxWorldTriangles) {
    child.Fail(fmt::format("holds {} vertices and {} triangles, more than {} and {}", counts[0],
                           counts[1], kMaxMeshVertices, kMaxWorldTriangles));
  }
  TriangleMesh mesh;
  mesh.source = path;
  mesh.vertices_W.resize(counts[0]);
  mesh.triangles.resize(counts[1]);
  if (!child.Read(mesh.vertices_W.data(), counts[0] * sizeof(Vec3)) ||
      !child.Read(mesh.triangles.data(), counts[1] * sizeof(Eigen::Vector3i))) {
    truncated();
  }
  // The end of the answer is the child's exit.
  char extra = 0;
  if (child.Read(&extra, 1)) child.Fail("the importer's answer is longer than it says");
  (void)child.Ended();
  // The child's checks, again: its answer is only bytes.
  for (const Vec3& v : mesh.vertices_W) {
    if (!v.allFinite()) child.Fail("the importer gave a vertex that is not finite");
  }
  const auto n = static_cast<int>(counts[0]);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      child.Fail("the importer gave a triangle whose index is out of range");
    }
  }
  return mesh;
}

}  // namespace detail
}  // namespace eaae::io
