// cairn-forward: moved to cairn/components/shutdown.h; remove after merge
#pragma once
#include "cairn/components/shutdown.h"
