#pragma once
// Every GL call checked (docs/design.md, errors): a recorded GL error becomes an InternalError.

namespace cl::gl {

// Throws InternalError naming `where` if GL has recorded an error.
void checkGl(const char* where);

}  // namespace cl::gl
