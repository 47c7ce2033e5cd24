# Builds the C examples against the static library.
#   make            build the library (the top-level Makefile's `make lib`:
#                   profile capi, release with panic = abort) and the examples
#   make run        build and run them
#   make liggghts   build and run the LIGGGHTS wrapper (needs liggghts,
#                   libliggghts-dev and mpi-default-dev)
ROOT     := $(abspath ..)
LIBDIR   := $(ROOT)/target/capi
CFLAGS   ?= -std=c99 -O2 -Wall -Wextra -Wpedantic -Werror
CXXFLAGS ?= -O2 -Wall -Wextra -Werror
LDLIBS   := $(LIBDIR)/libdem2d.a -lpthread -ldl -lm
EXAMPLES := build/two_disks build/periodic_assembly build/voidcell_file build/walled_box \
            build/scene_fabric build/header_twice

all: $(EXAMPLES)

$(LIBDIR)/libdem2d.a: $(wildcard $(ROOT)/src/*.rs $(ROOT)/src/*/*.rs)
	$(MAKE) -C $(ROOT) lib

build/%: %.c check.h $(LIBDIR)/libdem2d.a $(ROOT)/include/dem2d.h
	mkdir -p build && $(CC) $(CFLAGS) -I$(ROOT)/include $< -o $@ $(LDLIBS)

build/header_twice: header_twice.cpp $(ROOT)/include/dem2d.h
	mkdir -p build && $(CXX) $(CXXFLAGS) -I$(ROOT)/include $< -o $@ $(LDLIBS)

build/liggghts_voidcells: liggghts_voidcells.cpp $(LIBDIR)/libdem2d.a $(ROOT)/include/dem2d.h
	mkdir -p build && $(CXX) $(CXXFLAGS) -I$(ROOT)/include -isystem /usr/include/liggghts \
	  $(shell mpicxx --showme:compile | sed 's/-I/-isystem /g') $< -o $@ \
	  $(LDLIBS) -lliggghts $(shell mpicxx --showme:link)

run: all
	./build/two_disks && ./build/periodic_assembly && ./build/voidcell_file data/hex_patch.txt \
	  && ./build/walled_box && ./build/scene_fabric && ./build/header_twice

liggghts: build/liggghts_voidcells
	./build/liggghts_voidcells liggghts_monolayer.in 3 1000

clean:
	rm -rf build

.PHONY: all run liggghts clean
