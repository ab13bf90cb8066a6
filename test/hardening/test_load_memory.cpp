// Peak memory of a whole map load (docs/formats.md, mem_limit row). Each load runs in a forked
// child whose peak RSS (VmHWM, reset through /proc/self/clear_refs) is measured around it:
// - real and synthetic CityJSON / GeoJSON files cost at most the documented factor times their
//   size to read (the test prints the measured factors);
// - a load under map.mem_limit either succeeds or is refused, and its peak stays under the limit;
// - a JSON document denser than the estimate is stopped while it is parsed;
// - an allocation failure (a tool under a low address-space limit) is a message naming the file
//   and the size, with exit code 1.
#include "HardeningUtil.h"

#include "skyplan/city/CityModelLoader.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define SKYPLAN_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SKYPLAN_ASAN 1
#endif
#endif

namespace skyplan {
namespace {

using namespace hardening;

/// detail::kJsonLoadFactor (src/map/MapFileUtil.h), the documented estimate.
constexpr double kDocumentedJsonFactor = 14.0;

long long statusKb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::stoll(line.substr(k.size()));
  return -1;
}

struct Peak {
  bool measured = false;  // the kernel could reset the peak
  bool ok = false;        // the load returned
  double mb = 0;          // peak RSS growth during the load, MB
  std::string error;      // the MapError, when refused
};

/// Runs `load` in a child process and measures its peak RSS growth.
Peak peakOf(const std::function<void()>& load) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    std::string out;
    bool reset = false;
    ::malloc_trim(0);  // memory the parent freed would otherwise be reused unseen
    {
      std::ofstream clear("/proc/self/clear_refs");
      clear << "5";  // resets VmHWM to the current RSS
      clear.close();
      reset = bool(clear) && statusKb("VmHWM") <= statusKb("VmRSS") + 64;
    }
    const long long before = statusKb("VmHWM");
    bool ok = false;
    std::string error;
    try {
      load();
      ok = true;
    } catch (const std::exception& e) {
      error = e.what();
    }
    const long long after = statusKb("VmHWM");
    out = std::string(reset ? "1" : "0") + " " + (ok ? "1" : "0") + " " +
          std::to_string(after - before) + "\n" + error;
    const ssize_t w = ::write(fds[1], out.data(), out.size());
    (void)w;
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string got;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) got.append(buf, std::size_t(n));
  ::close(fds[0]);
  int st = 0;
  ::waitpid(pid, &st, 0);
  Peak p;
  std::istringstream in(got);
  int reset = 0, ok = 0;
  long long kb = 0;
  in >> reset >> ok >> kb;
  in.get();
  std::getline(in, p.error, '\0');
  p.measured = reset == 1;
  p.ok = ok == 1;
  p.mb = double(kb) * 1024.0 / 1e6;
  return p;
}

double fileMb(const std::string& path) { return double(slurp(path).size()) / 1e6; }

/// A CityJSON file of `n` LOD1 block buildings (8 vertices, 6 faces each; integer vertices with a
/// millimetre transform, as real files store them) with a few string attributes each.
std::string syntheticCityJson(int n) {
  std::string s = R"({"type":"CityJSON","version":"2.0","transform":{"scale":[0.001,0.001,0.001],"translate":[84000.0,447000.0,0.0]},"CityObjects":{)";
  for (int b = 0; b < n; ++b) {
    const int v = 8 * b;
    char obj[1024];
    std::snprintf(obj, sizeof obj,
                  R"(%s"b%07d":{"type":"Building","attributes":{"status":"existing","source":"synthetic","storeys":"3"},"geometry":[{"type":"Solid","lod":"1.2","boundaries":[[[[%d,%d,%d,%d]],[[%d,%d,%d,%d]],[[%d,%d,%d,%d]],[[%d,%d,%d,%d]],[[%d,%d,%d,%d]],[[%d,%d,%d,%d]]]]}]})",
                  b ? "," : "", b, v, v + 3, v + 2, v + 1, v + 4, v + 5, v + 6, v + 7, v, v + 1, v + 5,
                  v + 4, v + 1, v + 2, v + 6, v + 5, v + 2, v + 3, v + 7, v + 6, v + 3, v, v + 4, v + 7);
    s += obj;
  }
  s += R"(},"vertices":[)";
  for (int b = 0; b < n; ++b) {
    const int x = 12000 * (b % 300), y = 12000 * (b / 300), h = 6000 + 137 * (b % 50);
    const int xs[4] = {x, x + 8000, x + 8000, x}, ys[4] = {y, y, y + 8000, y + 8000};
    for (int z : {0, h})
      for (int c = 0; c < 4; ++c) {
        char vtx[64];
        std::snprintf(vtx, sizeof vtx, "%s[%d,%d,%d]", (b || z || c) ? "," : "", xs[c], ys[c], z);
        s += vtx;
      }
  }
  s += "]}";
  return s;
}

/// A GeoJSON FeatureCollection of `n` square footprints (WGS84, 7 decimals) with a height.
std::string syntheticGeoJson(int n) {
  std::string s = R"({"type":"FeatureCollection","features":[)";
  for (int b = 0; b < n; ++b) {
    const double lon = 4.35 + 0.0002 * (b % 300), lat = 52.0 + 0.0002 * (b / 300), d = 0.0001;
    char f[768];
    std::snprintf(f, sizeof f,
                  R"(%s{"type":"Feature","id":%d,"properties":{"building":"yes","height":%.1f},"geometry":{"type":"Polygon","coordinates":[[[%.7f,%.7f],[%.7f,%.7f],[%.7f,%.7f],[%.7f,%.7f],[%.7f,%.7f]]]}})",
                  b ? "," : "", b, 6.0 + b % 20, lon, lat, lon + d, lat, lon + d, lat + d, lon, lat + d, lon, lat);
    s += f;
  }
  return s + "]}";
}

/// The synthetic files, one per process (ctest runs this binary's tests in parallel
/// processes), removed when the process ends.
struct TempFile {
  std::string path;
  TempFile(const std::string& name, const std::string& bytes) : path(write(name, bytes)) {}
  ~TempFile() { std::remove(path.c_str()); }
};
std::string perProcess(const std::string& name) { return std::to_string(::getpid()) + "_" + name; }
const std::string& bigCityJson() {
  static const TempFile f(perProcess("load_synthetic.city.json"), syntheticCityJson(60000));
  return f.path;
}
const std::string& bigGeoJson() {
  static const TempFile f(perProcess("load_synthetic.geojson"), syntheticGeoJson(100000));
  return f.path;
}

TEST(LoadMemory, ReadingJsonCostsAtMostTheDocumentedFactor) {
#ifdef SKYPLAN_ASAN
  GTEST_SKIP() << "peak RSS measures the real allocator; AddressSanitizer's redzones and "
                  "quarantine inflate it (the refusals are tested without RSS bounds elsewhere)";
#endif
  for (const std::string& path : {data("delft.json"), data("rotterdam_subset.json"), bigCityJson(), bigGeoJson()}) {
    const Peak p = peakOf([&] { readCityModelFile(path); });
    if (!p.measured) GTEST_SKIP() << "the kernel cannot reset the peak RSS (/proc/self/clear_refs)";
    ASSERT_TRUE(p.ok) << path << ": " << p.error;
    const double factor = p.mb / fileMb(path);
    std::printf("[ load ] %s: %.2f MB file, peak RSS +%.1f MB while read: %.1f x its size\n",
                path.c_str(), fileMb(path), p.mb, factor);
    // Small files: a fixed cost (the reader's own allocations, pages of code) dominates.
    EXPECT_LE(p.mb, kDocumentedJsonFactor * fileMb(path) + 2.0) << path;
  }
}

MapConfig cityConfig(const std::string& path, double mem_limit_mb, double resolution = 2.0) {
  MapConfig mc;
  mc.source = mc.source_path = path;
  mc.resolution = resolution;
  mc.mem_limit_mb = mem_limit_mb;
  return mc;
}

TEST(LoadMemory, ALoadStaysUnderMemLimitOrIsRefusedBeforeReading) {
#ifdef SKYPLAN_ASAN
  GTEST_SKIP() << "peak RSS measures the real allocator; AddressSanitizer's redzones and "
                  "quarantine inflate it (the refusals are tested without RSS bounds elsewhere)";
#endif
  const std::string path = bigCityJson();
  const double size = fileMb(path);
  // Over the estimate: refused before reading, naming the file and the MB it needs.
  {
    const Peak p = peakOf([&] { buildMap(cityConfig(path, size * 6)); });
    if (!p.measured) GTEST_SKIP() << "the kernel cannot reset the peak RSS (/proc/self/clear_refs)";
    EXPECT_FALSE(p.ok);
    for (const char* part : {"load_synthetic.city.json", "needs about", "MB", "map.mem_limit"})
      EXPECT_NE(p.error.find(part), std::string::npos) << p.error << " lacks " << part;
    EXPECT_LT(p.mb, 5.0) << "read before it was refused";
  }
  // Within the estimate: loads, and its peak stays under the limit.
  {
    const double limit = size * kDocumentedJsonFactor + 50;
    const Peak p = peakOf([&] { buildMap(cityConfig(path, limit)); });
    EXPECT_TRUE(p.ok) << p.error;
    std::printf("[ load ] buildMap of %s (%.1f MB) at mem_limit %.0f MB: peak RSS +%.1f MB\n",
                path.c_str(), size, limit, p.mb);
    EXPECT_LE(p.mb, limit);
  }
}

TEST(LoadMemory, ADocumentDenserThanTheEstimateIsStoppedWhileParsed) {
#ifdef SKYPLAN_ASAN
  GTEST_SKIP() << "peak RSS measures the real allocator; AddressSanitizer's redzones and "
                  "quarantine inflate it (the refusals are tested without RSS bounds elsewhere)";
#endif
  // 3 bytes of text per empty object, each costing a value slot and a std::map: far denser than
  // any city file, so the check before reading lets it through and the parse must stop it.
  std::string s = R"({"type":"CityJSON","version":"2.0","CityObjects":{},"vertices":[],"x":[)";
  for (int i = 0; i < 2000000; ++i) s += i ? ",{}" : "{}";
  s += "]}";
  const TempFile file("load_dense.json", s);
  const std::string& path = file.path;
  const double limit = fileMb(path) * kDocumentedJsonFactor + 10;
  const Peak p = peakOf([&] { buildMap(cityConfig(path, limit)); });
  if (!p.measured) GTEST_SKIP() << "the kernel cannot reset the peak RSS (/proc/self/clear_refs)";
  EXPECT_FALSE(p.ok);
  for (const char* part : {"load_dense.json", "parsed document", "map.mem_limit"})
    EXPECT_NE(p.error.find(part), std::string::npos) << p.error << " lacks " << part;
  std::printf("[ load ] dense %.1f MB document at mem_limit %.0f MB: stopped at peak RSS +%.1f MB\n",
              fileMb(path), limit, p.mb);
  EXPECT_LE(p.mb, limit);
  // With room for it, the same document parses (and is then refused as not a city: no buildings).
  const Peak q = peakOf([&] { buildMap(cityConfig(path, 1000)); });
  EXPECT_FALSE(q.ok);
  EXPECT_EQ(q.error.find("parsed document"), std::string::npos) << q.error;
  std::printf("[ load ] the same document parsed in full: peak RSS +%.1f MB (%.0f x its size)\n", q.mb,
              q.mb / fileMb(path));
}

TEST(LoadMemory, MovingAiTextAndGridCountTogether) {
  // A 1000 x 1000 x 10 grid (10 MB, 20 MB with its buffer) from a ~20 MB file (each voxel
  // listed twice): within a 25 MB limit the grid alone fits, the text with it does not.
  std::string s = "voxel 1000 1000 10\n";
  for (int i = 0; i < 2000000; ++i)
    s += std::to_string(i % 1000) + " " + std::to_string((i / 1000) % 1000) + " 1\n";
  const TempFile file("load_text.3dmap", s);
  const std::string& path = file.path;
  MapConfig mc;
  mc.source = mc.source_path = path;
  mc.buffer = 0;
  ASSERT_GT(s.size(), 19000000u);
  mc.mem_limit_mb = 25;
  expectThrowWith<MapError>([&] { buildMap(mc); }, {"load_text.3dmap", "exceeds the limit"}, "text + grid");
  mc.mem_limit_mb = 15;
  expectThrowWith<MapError>([&] { buildMap(mc); }, {"load_text.3dmap", "map.mem_limit"}, "text alone");
  mc.mem_limit_mb = 40;
  EXPECT_EQ(buildMap(mc).grid.nx(), 1000);
}

// The tools under a low address-space limit, with a map.mem_limit that lets the load try: the
// allocation fails, and the tool says so, naming the file and the size.
#ifdef SKYPLAN_TOOL
TEST(LoadMemory, AllocationFailureInAToolIsAMessageNamingTheFileAndSize) {
#ifdef SKYPLAN_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: an address-space limit "
                  "cannot make a single allocation fail under it";
#else
  struct Case {
    std::string cfg, file;
    std::vector<std::string> parts;
  };
  write("oom_grid.3dmap", "voxel 2000 2000 200\n1 1 1\n");  // 800 MB grid from a tiny file
  const std::string geo = bigGeoJson();
  const std::string geo_name = geo.substr(geo.find_last_of('/') + 1);
  const std::vector<Case> cases = {
      {"[map]\nsize = 2000 2000 200\nmem_limit = 100000\n", "generated map",
       {"generated map", "out of memory", "1600 MB", "2000x2000x200"}},
      {"[map]\nsource = hardening_oom_grid.3dmap\nmem_limit = 100000\n", "hardening_oom_grid.3dmap",
       {"hardening_oom_grid.3dmap", "out of memory", "MB"}},
      {"[map]\nsource = " + geo_name + "\nmem_limit = 100000\n", geo_name, {geo_name, "out of memory", "MB"}},
  };
  for (const Case& c : cases) {
    const std::string cfg = write("oom.cfg", c.cfg);
    // The tool's own start needs its libraries mapped; 450 MB of address space holds them and a
    // small map, not an 800 MB grid or a 60 MB GeoJSON file's document.
    const ToolRun r = runTool("ulimit -v 450000; timeout 60 " + std::string(SKYPLAN_TOOL), "map --config " + cfg);
    EXPECT_EQ(r.code, 1) << c.file << ": " << r.err;
    for (const std::string& part : c.parts)
      EXPECT_NE(r.err.find(part), std::string::npos) << c.file << ": '" << r.err << "' lacks " << part;
    EXPECT_EQ(r.err.find("std::bad_alloc"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("skyplan map: error:"), std::string::npos) << r.err;
    std::printf("[ load ] under ulimit -v 450000: %s", r.err.c_str());
  }
  // A reader called directly (skyplan scen reads the .3dmap itself, not through buildMap).
  {
    write("oom_scen.3dscen", "version 1\nhardening_oom_grid.3dmap\n1 1 2 1 1 3 1 1\n");
    const ToolRun r = runTool("ulimit -v 450000; timeout 60 " + std::string(SKYPLAN_TOOL),
                              "scen --map " + tmp("oom_grid.3dmap") + " --scen " + tmp("oom_scen.3dscen"));
    EXPECT_EQ(r.code, 1) << r.err;
    for (const char* part : {"hardening_oom_grid.3dmap", "out of memory while reading the Moving AI .3dmap map", "MB"})
      EXPECT_NE(r.err.find(part), std::string::npos) << "scen: '" << r.err << "' lacks " << part;
    EXPECT_EQ(r.err.find("std::bad_alloc"), std::string::npos) << r.err;
    std::printf("[ load ] under ulimit -v 450000: %s", r.err.c_str());
  }
#ifdef SKYPLAN_PLANBENCH
  const std::string cfg = write("oom_bench.cfg",
                                "[problem]\nstart.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\ngoal.x = 9.5\n"
                                "goal.y = 9.5\ngoal.z = 1.5\n[map]\nsize = 2000 2000 200\nmem_limit = 100000\n");
  const ToolRun r = runTool("ulimit -v 450000; timeout 60 " + std::string(SKYPLAN_PLANBENCH), cfg + " --quiet");
  EXPECT_EQ(r.code, 1) << r.err;
  for (const char* part : {"planbench: error:", "out of memory", "1600 MB"})
    EXPECT_NE(r.err.find(part), std::string::npos) << "planbench: '" << r.err << "' lacks " << part;
  EXPECT_EQ(r.err.find("std::bad_alloc"), std::string::npos) << r.err;
  std::printf("[ load ] under ulimit -v 450000: %s", r.err.c_str());
#endif
#endif
}
#endif

}  // namespace
}  // namespace skyplan
