#include "dynamics_client/import/vrml_reader.h"

#include <mutex>
#include <regex>
#include <stdexcept>

#include <Inventor/SbLinear.h>
#include <Inventor/SoDB.h>
#include <Inventor/SoInput.h>
#include <Inventor/SoPrimitiveVertex.h>
#include <Inventor/actions/SoCallbackAction.h>
#include <Inventor/errors/SoReadError.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoShape.h>

#include "dynamics_client/import/import_limits.h"

namespace bathyray {
namespace {

std::mutex& CoinMutex() {
  static std::mutex m;
  return m;
}

struct Collector {
  TriangleMesh mesh;
};

void AddVertex(SoCallbackAction* action, const SoPrimitiveVertex* v, Collector* c) {
  SbVec3f p;
  action->getModelMatrix().multVecMatrix(v->getPoint(), p);
  c->mesh.vertices_m.emplace_back(p[0], p[1], p[2]);
}

void OnTriangle(void* data, SoCallbackAction* action, const SoPrimitiveVertex* v1,
                const SoPrimitiveVertex* v2, const SoPrimitiveVertex* v3) {
  auto* c = static_cast<Collector*>(data);
  const auto base = static_cast<uint32_t>(c->mesh.vertices_m.size());
  AddVertex(action, v1, c);
  AddVertex(action, v2, c);
  AddVertex(action, v3, c);
  c->mesh.triangles.push_back({base, base + 1, base + 2});
}

void OnReadError(const SoError* error, void* data) {
  auto* messages = static_cast<std::string*>(data);
  if (!messages->empty()) *messages += "; ";
  *messages += error->getDebugString().getString();
}

}  // namespace

TriangleMesh ReadVrmlTriangles(const std::string& content, const std::string& file) {
  CheckImportFileSize(content, file, "the VRML reader (Coin)");
  const std::lock_guard<std::mutex> lock(CoinMutex());
  static const bool initialised = [] {
    SoDB::init();
    return true;
  }();
  (void)initialised;
  std::string messages;
  SoReadError::setHandlerCallback(OnReadError, &messages);
  SoInput input;
  input.setBuffer(content.data(), content.size());
  SoSeparator* root = SoDB::readAll(&input);
  SoReadError::setHandlerCallback(nullptr, nullptr);
  if (root == nullptr || !messages.empty()) {
    if (root != nullptr) {
      root->ref();
      root->unref();
    }
    // Coin's messages read "... Occurred at line N in ...": lift the line to the front.
    std::smatch match;
    static const std::regex line_re("line (\\d+)");
    std::string where = file;
    if (std::regex_search(messages, match, line_re)) {
      where += ':';
      where += match[1].str();
    }
    std::string clean = messages;
    for (char& ch : clean) {
      if (ch == '\n') ch = ' ';
    }
    throw std::runtime_error(where + ": not a readable VRML97/Inventor file: " +
                             (clean.empty() ? std::string("unknown error") : clean));
  }
  root->ref();
  Collector collector;
  SoCallbackAction action;
  action.addTriangleCallback(SoShape::getClassTypeId(), OnTriangle, &collector);
  action.apply(root);
  root->unref();
  if (collector.mesh.triangles.empty()) throw std::runtime_error(file + ": no geometry");
  return std::move(collector.mesh);
}

}  // namespace bathyray
