/*
 * Status checks shared by the C examples: CHECK returns 1 from the calling
 * function (printing the call and the code's name) unless the call gives
 * DEM2D_STATUS_OK; EXPECT does so unless it gives the expected code.
 */
#ifndef DEM2D_EXAMPLES_CHECK_H
#define DEM2D_EXAMPLES_CHECK_H

#include "dem2d.h"

#include <stdio.h>

#define CHECK(call)                                                        \
    do {                                                                   \
        dem2d_status s_ = (call);                                          \
        if (s_ != DEM2D_STATUS_OK) {                                       \
            fprintf(stderr, "%s:%d: %s -> %s\n", __FILE__, __LINE__, #call, \
                    dem2d_status_str(s_));                                 \
            return 1;                                                      \
        }                                                                  \
    } while (0)

#define EXPECT(call, code)                                                 \
    do {                                                                   \
        dem2d_status s_ = (call);                                          \
        if (s_ != (code)) {                                                \
            fprintf(stderr, "%s:%d: %s gave %s, expected %s\n", __FILE__,  \
                    __LINE__, #call, dem2d_status_str(s_),                 \
                    dem2d_status_str(code));                               \
            return 1;                                                      \
        }                                                                  \
    } while (0)

#endif
