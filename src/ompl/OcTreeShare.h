#pragma once
// Private: toOcTree's result as a shared const tree, whatever smart pointer (or value) it is.

#include <octomap/OcTree.h>

#include <memory>
#include <utility>

namespace skyplan {
namespace detail {

inline std::shared_ptr<const octomap::OcTree> shareTree(std::shared_ptr<octomap::OcTree> t) {
  return t;
}
inline std::shared_ptr<const octomap::OcTree> shareTree(std::shared_ptr<const octomap::OcTree> t) {
  return t;
}
inline std::shared_ptr<const octomap::OcTree> shareTree(std::unique_ptr<octomap::OcTree> t) {
  return std::shared_ptr<const octomap::OcTree>(std::move(t));
}
inline std::shared_ptr<const octomap::OcTree> shareTree(octomap::OcTree&& t) {
  return std::make_shared<const octomap::OcTree>(std::move(t));
}

}  // namespace detail
}  // namespace skyplan
