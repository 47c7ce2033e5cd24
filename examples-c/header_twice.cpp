// The header compiles as C++ and may be included twice.
#include "dem2d.h"
#include "dem2d.h"

int main() {
    uint32_t a = 0, b = 0, c = 0;
    return dem2d_version(&a, &b, &c) == DEM2D_STATUS_OK && a == DEM2D_VERSION_MAJOR ? 0 : 1;
}
