#include "node/render/pass_timer.hpp"

#include "core/check.hpp"
#include "node/gl/check.hpp"

namespace cl {

PassTimer::PassTimer(std::vector<PassTime>& out, const PassObserver* observer, bool gl)
    : out_(out), observer_(observer), gl_(gl) {
  if (gl_) last_ = stamp();
}

PassTimer::~PassTimer() {
  if (!queries_.empty()) glDeleteQueries(static_cast<GLsizei>(queries_.size()), queries_.data());
}

GLuint PassTimer::stamp() {
  GLuint query = 0;
  glGenQueries(1, &query);
  glQueryCounter(query, GL_TIMESTAMP);
  queries_.push_back(query);
  return query;
}

void PassTimer::lap(const char* name, bool gpu) {
  CL_CHECK(!finished_);
  const auto now = std::chrono::steady_clock::now();
  out_.push_back({name, std::chrono::duration<double, std::milli>(now - start_).count()});
  start_ = now;
  if (gl_) {
    const GLuint previous = last_;
    last_ = stamp();
    if (gpu) gpuLaps_.push_back({out_.size() - 1, last_, previous});
  }
  if (observer_ && *observer_) (*observer_)(name);
}

void PassTimer::finish() {
  if (finished_) return;
  finished_ = true;
  for (const GpuLap& l : gpuLaps_) {
    GLuint64 begin = 0, end = 0;
    glGetQueryObjectui64v(l.previous, GL_QUERY_RESULT, &begin);
    glGetQueryObjectui64v(l.query, GL_QUERY_RESULT, &end);
    out_[l.index].milliseconds = end > begin ? static_cast<double>(end - begin) * 1e-6 : 0.0;
  }
  if (gl_) gl::checkGl("reading the pass timestamps");
}

}  // namespace cl
