// cairn-forward: moved to cairn/components/component_config.h; remove after merge
#pragma once
#include "cairn/components/component_config.h"
