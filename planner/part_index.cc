#include "planner/part_index.h"

#include <ostream>

namespace asmv::planner {

std::ostream& operator<<(std::ostream& out, PartIndex part) { return out << 'P' << part.value(); }

std::ostream& operator<<(std::ostream& out, Vertex vertex) { return out << 'v' << vertex.value(); }

}  // namespace asmv::planner
