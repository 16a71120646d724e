// cairn-forward: moved to cairn/components/perception_component.h; remove after merge
#pragma once
#include "cairn/components/perception_component.h"
