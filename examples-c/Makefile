# Builds the C examples against the static library.
#   make            build the library (release) and the examples
#   make run        build and run them
ROOT     := $(abspath ..)
LIBDIR   := $(ROOT)/target/release
CFLAGS   ?= -std=c99 -O2 -Wall -Wextra -Wpedantic -Werror
CXXFLAGS ?= -O2 -Wall -Wextra -Werror
LDLIBS   := $(LIBDIR)/libdem2d.a -lpthread -ldl -lm

all: build/two_disks build/header_twice

$(LIBDIR)/libdem2d.a:
	cd $(ROOT) && cargo rustc --release --lib --features capi --crate-type staticlib

build/%: %.c $(LIBDIR)/libdem2d.a $(ROOT)/include/dem2d.h
	mkdir -p build && $(CC) $(CFLAGS) -I$(ROOT)/include $< -o $@ $(LDLIBS)

build/%: %.cpp $(LIBDIR)/libdem2d.a $(ROOT)/include/dem2d.h
	mkdir -p build && $(CXX) $(CXXFLAGS) -I$(ROOT)/include $< -o $@ $(LDLIBS)

run: all
	./build/two_disks && ./build/header_twice

clean:
	rm -rf build

.PHONY: all run clean
