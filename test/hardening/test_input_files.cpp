// Inputs that are not regular files (docs/bad-input.md): every reader opens without blocking,
// fstat()s the opened descriptor and refuses a FIFO, a character device (/dev/zero, /dev/null),
// a directory, and a symlink to any of them, naming the path and what it is; a symlink to a
// regular file is read. Over-size files are refused before reading with their size and the
// cap. Through the library (ConfigError / MapError) and the tools (with a timeout: none may hang).
#include "HardeningUtil.h"

#include "skyplan/city/CityJson.h"
#include "skyplan/city/CityModelLoader.h"
#include "skyplan/city/GeoJson.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

namespace skyplan {
namespace {

using namespace hardening;

/// A fresh FIFO at tmp(name) (no writer: opening it for reading would block without O_NONBLOCK).
std::string fifo(const std::string& name) {
  const std::string p = tmp(name);
  ::unlink(p.c_str());
  EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0) << p;
  return p;
}
std::string symlinkTo(const std::string& target, const std::string& name) {
  const std::string p = tmp(name);
  ::unlink(p.c_str());
  EXPECT_EQ(::symlink(target.c_str(), p.c_str()), 0) << p;
  return p;
}
std::string directory(const std::string& name) {
  const std::string p = tmp(name);
  ::mkdir(p.c_str(), 0700);
  return p;
}
/// A sparse regular file of `bytes` (nothing written: refused before it is read).
std::string sparse(const std::string& name, long long bytes) {
  const std::string p = write(name, "");
  EXPECT_EQ(::truncate(p.c_str(), bytes), 0) << p;
  return p;
}

/// Every reader of a file with extension `ext`, called on `path`.
std::vector<std::pair<std::string, std::function<void(const std::string&)>>> readers() {
  return {
      {".cfg", [](const std::string& p) { ConfigFile::load(p); }},
      {".bt", [](const std::string& p) { readOctoMap(p, UnknownPolicy::Obstacle); }},
      {".ot", [](const std::string& p) { readOctoMap(p, UnknownPolicy::Obstacle); }},
      {".3dmap", [](const std::string& p) { readMovingAiMap(p); }},
      {".3dscen", [](const std::string& p) { readMovingAiScenario(p); }},
      {".city.json", [](const std::string& p) { readCityJson(p); }},
      {".geojson", [](const std::string& p) { readGeoJson(p); }},
      {".json", [](const std::string& p) { readCityModelFile(p); }},
      {".bt (buildMap)", [](const std::string& p) {
         MapConfig mc;
         mc.source = mc.source_path = p;
         buildMap(mc);
       }},
  };
}

/// The file name a case gets for a reader: buildMap dispatches by the extension.
std::string nameFor(const std::string& stem, const std::string& ext) {
  return stem + ext.substr(0, ext.find(' '));
}

void expectRefused(const std::string& ext, const std::function<void(const std::string&)>& read,
                   const std::string& path, const std::string& kind) {
  try {
    read(path);
    ADD_FAILURE() << ext << ": " << path << " was read";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    const bool typed = dynamic_cast<const MapError*>(&e) || dynamic_cast<const ConfigError*>(&e);
    EXPECT_TRUE(typed) << ext << ": " << what;
    EXPECT_NE(what.find(path), std::string::npos) << ext << ": '" << what << "' lacks the path";
    EXPECT_NE(what.find(kind), std::string::npos) << ext << ": '" << what << "' lacks '" << kind << "'";
  }
}

TEST(InputFiles, NonRegularFilesAreRefusedByEveryReaderNamingWhatTheyAre) {
  for (const auto& [ext, read] : readers()) {
    const std::string f = fifo(nameFor("fifo", ext));
    expectRefused(ext, read, f, "is a FIFO");
    const std::string z = symlinkTo("/dev/zero", nameFor("to_zero", ext));
    expectRefused(ext, read, z, "is a character device");
    const std::string d = directory(nameFor("a_dir", ext));
    expectRefused(ext, read, d, "is a directory");
    const std::string dd = symlinkTo(d, nameFor("to_dir", ext));
    expectRefused(ext, read, dd, "is a directory");
    ::unlink(f.c_str());
  }
  for (const char* dev : {"/dev/zero", "/dev/null"}) {
    expectRefused(".cfg", [](const std::string& p) { ConfigFile::load(p); }, dev, "is a character device");
    expectRefused(".bt", [](const std::string& p) { readOctoMap(p, UnknownPolicy::Obstacle); }, dev,
                  "is a character device");
    expectRefused(".json", [](const std::string& p) { readCityModelFile(p); }, dev, "is a character device");
  }
}

TEST(InputFiles, ASymlinkToARegularFileIsRead) {
  EXPECT_NO_THROW(ConfigFile::load(symlinkTo(data("delft.cfg"), "link.cfg")));
  EXPECT_EQ(readMovingAiMap(symlinkTo(data("Simple.3dmap"), "link.3dmap")).nx(),
            readMovingAiMap(data("Simple.3dmap")).nx());
  EXPECT_FALSE(readMovingAiScenario(symlinkTo(data("Simple.3dmap.3dscen"), "link.3dscen")).problems.empty());
  EXPECT_NO_THROW(readOctoMap(symlinkTo(data("geb079.bt"), "link.bt"), UnknownPolicy::Obstacle));
  EXPECT_FALSE(readCityModelFile(symlinkTo(data("delft.json"), "link.json")).buildings.empty());
  // A chain of links.
  EXPECT_NO_THROW(ConfigFile::load(symlinkTo(tmp("link.cfg"), "link2.cfg")));
}

TEST(InputFiles, OverSizeFilesAreRefusedBeforeReadingWithSizeAndCap) {
  // Config and scenario files: at most 64 MiB.
  const std::string cfg = sparse("big.cfg", (64LL << 20) + 1);
  expectThrowWith<ConfigError>([&] { ConfigFile::load(cfg); }, {cfg, "67108865 bytes", "cap of 67108864 bytes"});
  const std::string scen = sparse("big.3dscen", (64LL << 20) + 1);
  expectThrowWith<MapError>([&] { readMovingAiScenario(scen); }, {scen, "67108865 bytes", "cap of"});
  // A 100 MB JSON file at mem_limit 500: its text and document would need about 1400 MB.
  const std::string json = sparse("big.city.json", 100000000);
  MapConfig mc;
  mc.source = mc.source_path = json;
  mc.mem_limit_mb = 500;
  expectThrowWith<MapError>([&] { buildMap(mc); }, {json, "100 MB", "needs about 1400 MB", "map.mem_limit = 500 MB"});
  CityReadOptions o;
  o.mem_limit_mb = 500;
  expectThrowWith<MapError>([&] { readCityJson(json, o); }, {json, "needs about 1400 MB"});
  // An octree or .3dmap file larger than mem_limit.
  for (const std::string ext : {".bt", ".3dmap"}) {
    const std::string p = sparse("big" + ext, 100000000);
    mc.source = mc.source_path = p;
    mc.mem_limit_mb = 50;
    expectThrowWith<MapError>([&] { buildMap(mc); }, {p, "100 MB", "map.mem_limit = 50 MB"}, ext);
  }
}

#if defined(SKYPLAN_TOOL) && defined(SKYPLAN_PLANBENCH)
TEST(InputFiles, ToolsRefuseNonRegularInputsWithoutHanging) {
  const std::string tool = "timeout 30 " + std::string(SKYPLAN_TOOL);
  const std::string bench = "timeout 30 " + std::string(SKYPLAN_PLANBENCH);
  struct Case {
    std::string cmd, args, path, kind;
  };
  const std::string cf = fifo("tool_fifo.cfg"), mf = fifo("tool_fifo.json");
  const std::string cz = symlinkTo("/dev/zero", "tool_zero.cfg");
  const std::string cfg = write("tool_src_fifo.cfg", "[problem]\nstart.x = 1\nstart.y = 1\nstart.z = 1\ngoal.x = 2\ngoal.y = 2\n"
                                "goal.z = 1\n[map]\nsource = hardening_tool_fifo.json\n");
  const std::vector<Case> cases = {
      {tool, "map --config " + cf, cf, "is a FIFO"},
      {tool, "map --config " + cz, cz, "is a character device"},
      {tool, "map --config /dev/null", "/dev/null", "is a character device"},
      {tool, "map --config " + cfg, mf, "is a FIFO"},
      {tool, "plan --config " + cf, cf, "is a FIFO"},
      {tool, "scen --map " + symlinkTo("/dev/zero", "tool_zero.3dmap") + " --scen " + data("Simple.3dmap.3dscen"),
       tmp("tool_zero.3dmap"), "is a character device"},
      {bench, cf, cf, "is a FIFO"},
      {bench, cz, cz, "is a character device"},
      {bench, cfg, mf, "is a FIFO"},
  };
  for (const Case& c : cases) {
    const ToolRun r = runTool(c.cmd, c.args);
    EXPECT_EQ(r.code, 1) << c.args << ": " << r.err;  // 124: timed out (hung)
    EXPECT_NE(r.err.find(c.path), std::string::npos) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.kind), std::string::npos) << c.args << ": " << r.err;
  }
}
#endif

}  // namespace
}  // namespace skyplan
