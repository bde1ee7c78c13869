// The `guided` controller's export (guided_controller.h, README.md).
#include "guided_controller.h"

LADDER_EXPORT_CONTROLLER(ladder::guided::GuidedController)
