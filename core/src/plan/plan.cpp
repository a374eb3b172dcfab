#include "trueseams/plan/plan.h"

namespace trueseams {

const char* operationKindName(OperationKind kind) {
  switch (kind) {
    case OperationKind::Seam: return "seam";
    case OperationKind::EdgeFinish: return "hem";
    case OperationKind::PieceFold: return "fold";
  }
  return "seam";
}

}  // namespace trueseams
