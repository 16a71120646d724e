// cairn-forward: moved to cairn/components/reasoning_component.h; remove after merge
#pragma once
#include "cairn/components/reasoning_component.h"
