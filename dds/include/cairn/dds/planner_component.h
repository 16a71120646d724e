// cairn-forward: moved to cairn/components/planner_component.h; remove after merge
#pragma once
#include "cairn/components/planner_component.h"
