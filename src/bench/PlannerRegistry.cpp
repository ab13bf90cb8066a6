#include "skyplan/bench/PlannerRegistry.h"

#include "skyplan/bench/BenchmarkRunner.h"

#include "skyplan/config/ConfigFile.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"

#include "config/Text.h"

#include <ompl/base/GenericParam.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>

namespace skyplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

using text::lower;
using text::trim;

template <typename T>
bool isParam(const ob::GenericParam& p) {
  return dynamic_cast<const ob::SpecificParam<T>*>(&p) != nullptr;
}

bool parseStrictInteger(const std::string& text, bool allowNegative, long double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  std::size_t i = 0;
  if (t[0] == '+' || t[0] == '-') {
    if (t[0] == '-' && !allowNegative) return false;
    i = 1;
  }
  if (i == t.size()) return false;
  for (std::size_t k = i; k < t.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(t[k]))) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (errno == ERANGE) return false;
  out = static_cast<long double>(v);
  return true;
}

/// A declared range: numeric [lo, hi], or a list of allowed values. Returns false when the
/// suggestion is absent or not in one of OMPL's conventional forms (then nothing is checked).
struct Range {
  bool numeric = false;
  double lo = 0, hi = 0;
  std::vector<std::string> values;
};

bool parseRange(const std::string& suggestion, Range& out) {
  const std::string s = trim(suggestion);
  if (s.empty()) return false;
  if (s.find(':') != std::string::npos) {
    std::vector<double> parts;
    std::stringstream ss(s);
    std::string tok;
    while (std::getline(ss, tok, ':')) {
      double d = 0;
      if (!parseFiniteDouble(tok, d)) return false;
      parts.push_back(d);
    }
    if (parts.size() != 2 && parts.size() != 3) return false;
    out.numeric = true;
    out.lo = parts.front();
    out.hi = parts.back();
    return out.lo <= out.hi;
  }
  if (s.find(',') != std::string::npos) {
    std::stringstream ss(s);
    std::string tok;
    while (std::getline(ss, tok, ',')) out.values.push_back(trim(tok));
    return !out.values.empty();
  }
  return false;
}

template <typename P>
PlannerFactory factoryOf() {
  return [](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
    return std::make_shared<P>(si);
  };
}

/// BIT* and ABIT* with the progress properties that walk their containers (free states, graph
/// vertices) removed: OMPL's Benchmark samples progress properties on a thread of
/// its own while the planner runs, and these list the GNAT / queues the planner is changing
/// (OMPL 1.5.2: a segfault in BITstar::ImplicitGraph::numVertices seen in a planbench run of
/// data/city25.cfg). The best cost, iterations and collision-check counters stay.
template <class P>
class ProgressSafe : public P {
 public:
  explicit ProgressSafe(const ob::SpaceInformationPtr& si) : P(si) {
    for (const char* unsafe : {"current free states INTEGER", "current graph vertices INTEGER"})
      this->plannerProgressProperties_.erase(unsafe);
  }
};

}  // namespace

std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string key = lower(trim(name));
  std::string best;
  std::size_t best_d = 3;  // at most two edits count as a near miss
  for (const auto& c : candidates) {
    if (key.empty()) break;
    const std::size_t d = c.rfind(key + "_", 0) == 0 ? 1 : editDistance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

double omplTimeLimit(double seconds) { return std::min(seconds, kMaxOmplTimeLimit); }

UnknownPlannerError::UnknownPlannerError(const std::string& name,
                                         const std::vector<std::string>& known)
    : std::invalid_argument("unknown planner '" + name + "'" + didYouMean(name, known) +
                            "; known planners: " + joinNames(known)),
      name_(name) {}

ParamType paramType(const ob::GenericParam& p) {
  if (isParam<bool>(p)) return ParamType::Bool;
  if (isParam<int>(p) || isParam<long>(p) || isParam<long long>(p) || isParam<short>(p))
    return ParamType::Integer;
  if (isParam<unsigned int>(p) || isParam<unsigned long>(p) || isParam<unsigned long long>(p) ||
      isParam<unsigned short>(p) || isParam<std::size_t>(p))
    return ParamType::Unsigned;
  if (isParam<double>(p) || isParam<float>(p) || isParam<long double>(p)) return ParamType::Real;
  if (isParam<std::string>(p)) return ParamType::String;
  return ParamType::Other;
}

const char* toString(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::Integer: return "integer";
    case ParamType::Unsigned: return "unsigned integer";
    case ParamType::Real: return "real";
    case ParamType::String: return "string";
    default: return "value";
  }
}

void setPlannerParam(ob::Planner& planner, const std::string& param, const std::string& rawValue,
                     const std::string& label) {
  ob::ParamSet& ps = planner.params();
  const std::string where = "planner '" + label + "'";
  if (!ps.hasParam(param)) {
    std::vector<std::string> names;
    ps.getParamNames(names);
    throw PlannerParamError(ParamErrorKind::UnknownParameter,
                            where + " (" + planner.getName() + ") has no parameter '" + param +
                                "'; declared parameters: " +
                                (names.empty() ? std::string("none") : joinNames(names)));
  }
  const ob::GenericParamPtr& gp = ps.getParam(param);
  const ParamType type = paramType(*gp);
  const std::string value = trim(rawValue);
  std::string toSet = value;
  double numeric = 0.0;
  bool isNumeric = false;
  auto bad = [&](const std::string& expected) {
    throw PlannerParamError(ParamErrorKind::BadValue, where + ": parameter '" + param +
                                                          "' expects " + expected + ", got '" +
                                                          value + "'");
  };
  switch (type) {
    case ParamType::Bool: {
      const std::string v = lower(value);
      if (v == "1" || v == "true" || v == "yes" || v == "on") toSet = "1";
      else if (v == "0" || v == "false" || v == "no" || v == "off") toSet = "0";
      else bad("a boolean (1/0, true/false)");
      numeric = toSet == "1" ? 1.0 : 0.0;
      isNumeric = true;
      break;
    }
    case ParamType::Integer:
    case ParamType::Unsigned: {
      long double v = 0;
      if (!parseStrictInteger(value, type == ParamType::Integer, v))
        bad(type == ParamType::Integer ? "an integer" : "a non-negative integer");
      numeric = static_cast<double>(v);
      isNumeric = true;
      break;
    }
    case ParamType::Real: {
      if (!parseFiniteDouble(value, numeric)) bad("a finite real number");
      isNumeric = true;
      break;
    }
    default:
      break;
  }
  Range range;
  if (parseRange(gp->getRangeSuggestion(), range)) {
    if (range.numeric && isNumeric) {
      if (numeric < range.lo || numeric > range.hi) {
        throw PlannerParamError(ParamErrorKind::OutOfRange,
                                where + ": parameter '" + param + "' = " + value +
                                    " is outside its declared range [" + formatNumber(range.lo) +
                                    ", " + formatNumber(range.hi) + "]");
      }
    } else if (!range.numeric && type != ParamType::Bool) {
      bool found = false;
      for (const auto& allowed : range.values) {
        double a = 0;
        if (allowed == toSet || (isNumeric && parseFiniteDouble(allowed, a) && a == numeric))
          found = true;
      }
      if (!found) {
        throw PlannerParamError(ParamErrorKind::OutOfRange,
                                where + ": parameter '" + param + "' = " + value +
                                    " is not one of its declared values (" +
                                    gp->getRangeSuggestion() + ")");
      }
    }
  }
  bool accepted = false;
  std::string reason;
  try {
    accepted = gp->setValue(toSet);
  } catch (const std::exception& e) {  // skyplan's setters throw ompl::Exception for bad values
    reason = std::string(": ") + e.what();
  }
  if (!accepted) {
    throw PlannerParamError(ParamErrorKind::Rejected, where + ": parameter '" + param +
                                                          "' rejected the value '" + value + "'" +
                                                          reason);
  }
}

std::vector<ParamInfo> describeParams(const ob::Planner& planner) {
  std::vector<ParamInfo> out;
  for (const auto& [name, p] : planner.params().getParams()) {
    ParamInfo info;
    info.name = name;
    info.type = paramType(*p);
    info.range = p->getRangeSuggestion();
    info.default_value = p->getValue();
    out.push_back(std::move(info));
  }
  return out;
}

void PlannerRegistry::add(const std::string& name, const std::string& description,
                          PlannerFactory factory, bool optimizing) {
  if (name.empty() || !std::all_of(name.begin(), name.end(), [](unsigned char c) {
        return std::islower(c) || std::isdigit(c) || c == '_';
      })) {
    throw std::invalid_argument("planner name '" + name +
                                "' must be lower case letters, digits and '_'");
  }
  if (!factory) throw std::invalid_argument("planner '" + name + "': empty factory");
  entries_[name] = Entry{name, description, std::move(factory), optimizing};
}

const PlannerRegistry::Entry& PlannerRegistry::entry(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) throw UnknownPlannerError(name, names());
  return it->second;
}

std::vector<std::string> PlannerRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : entries_) out.push_back(name);
  return out;
}

ob::PlannerPtr PlannerRegistry::create(const std::string& name,
                                       const ob::SpaceInformationPtr& si) const {
  ob::PlannerPtr p = entry(name).factory(si);
  if (!p) throw std::runtime_error("planner factory for '" + name + "' returned no planner");
  return p;
}

PlannerRegistry PlannerRegistry::ompl() {
  PlannerRegistry r;
  // The issue's required set first, then the rest of OMPL's geometric planners that work on a
  // plain R^3 space with a motion validator.
  r.add("rrtstar", "OMPL RRT* (Karaman & Frazzoli 2011), asymptotically optimal",
        factoryOf<og::RRTstar>(), true);
  r.add("informed_rrtstar", "OMPL Informed RRT* (Gammell et al. 2014)",
        factoryOf<og::InformedRRTstar>(), true);
  r.add("rrtconnect", "OMPL RRT-Connect (Kuffner & LaValle 2000), first solution only",
        factoryOf<og::RRTConnect>());
  r.add("prm", "OMPL PRM (Kavraki et al. 1996)", factoryOf<og::PRM>(), true);
  r.add("prmstar", "OMPL PRM* (Karaman & Frazzoli 2011)", factoryOf<og::PRMstar>(), true);
  r.add("lazyprmstar", "OMPL Lazy PRM*", factoryOf<og::LazyPRMstar>(), true);
  r.add("fmt", "OMPL FMT* (Janson et al. 2015), fixed sample count",
        factoryOf<og::FMT>());
  r.add("bitstar", "OMPL BIT* (Gammell et al. 2015)", factoryOf<ProgressSafe<og::BITstar>>(), true);
  r.add("abitstar", "OMPL ABIT*", factoryOf<ProgressSafe<og::ABITstar>>(), true);
  r.add("aitstar", "OMPL AIT*", factoryOf<og::AITstar>(), true);
  r.add("bfmt", "OMPL bidirectional FMT*", factoryOf<og::BFMT>());
  r.add("rrt", "OMPL RRT", factoryOf<og::RRT>());
  r.add("lazyrrt", "OMPL Lazy RRT", factoryOf<og::LazyRRT>());
  r.add("sorrtstar", "OMPL Sorted Informed RRT*", factoryOf<og::SORRTstar>(), true);
  r.add("rrtsharp", "OMPL RRT#", factoryOf<og::RRTsharp>(), true);
  r.add("rrtxstatic", "OMPL RRTX (static)", factoryOf<og::RRTXstatic>(), true);
  r.add("lbtrrt", "OMPL LBT-RRT (asymptotically near-optimal)", factoryOf<og::LBTRRT>(),
        true);
  r.add("trrt", "OMPL T-RRT", factoryOf<og::TRRT>());
  r.add("bitrrt", "OMPL Bi-T-RRT", factoryOf<og::BiTRRT>());
  r.add("lazyprm", "OMPL Lazy PRM", factoryOf<og::LazyPRM>(), true);
  r.add("spars", "OMPL SPARS (asymptotically near-optimal roadmap)",
        factoryOf<og::SPARS>(), true);
  r.add("spars2", "OMPL SPARS2", factoryOf<og::SPARStwo>(), true);
  r.add("est", "OMPL EST", factoryOf<og::EST>());
  r.add("biest", "OMPL bidirectional EST", factoryOf<og::BiEST>());
  r.add("kpiece", "OMPL KPIECE1", factoryOf<og::KPIECE1>());
  r.add("bkpiece", "OMPL BKPIECE1", factoryOf<og::BKPIECE1>());
  r.add("lbkpiece", "OMPL LBKPIECE1", factoryOf<og::LBKPIECE1>());
  r.add("sbl", "OMPL SBL", factoryOf<og::SBL>());
  r.add("sst", "OMPL SST (geometric)", factoryOf<og::SST>(), true);
  return r;
}

PlannerRegistry skyplanPlannerRegistry() {
  PlannerRegistry r = PlannerRegistry::ompl();
  r.add("improved_astar",
        "skyplan improved A* (Chen et al.): adaptive weights, safety cost, line of sight, shortcut",
        [](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
          return std::make_shared<ImprovedAStar>(si);
        });
  r.add("astar", "skyplan traditional A* (the paper's baseline), 26-connected grid",
        [](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
          return std::make_shared<GridAStar>(si);
        });
  return r;
}

ob::SpaceInformationPtr makeProbeSpaceInformation() {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  space->setBounds(0.0, 10.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setup();
  return si;
}

}  // namespace skyplan
