# Install/unInstall package files in LAMMPS
# mode = 0/1/2 for uninstall/install/update
# Used by "make yes-user-rbc" / "make no-user-rbc" in a LAMMPS src tree
# and by the USER-RBC top-level CMake for the in-tree build.

mode=$1

action () {
  if (test $mode = 0) then
    rm -f ../$1
  elif (! cmp -s $1 ../$1) then
    if (test -z "$2" || test -e ../$2) then
      cp $1 ..
      if (test $mode = 2) then
        echo "  updating src/$1"
      fi
    fi
  elif (test -n "$2") then
    if (test ! -e ../$2) then
      rm -f ../$1
    fi
  fi
}

# every style and helper file of the package
for file in *.cpp *.h; do
  test -f ${file} && action $file
done

# the in-situ computes need Eigen's headers and FFTW3: PKG_SYSINC/PKG_SYSLIB of the make build
if (test $mode = 1) then
  if (test -e ../Makefile.package) then
    sed -i -e 's/[^ \t]*rbc_SYS[^ \t]* //g' ../Makefile.package
    sed -i -e 's|^PKG_SYSINC =[ \t]*|&$(rbc_SYSINC) |' ../Makefile.package
    sed -i -e 's|^PKG_SYSLIB =[ \t]*|&$(rbc_SYSLIB) |' ../Makefile.package
  fi
  if (test -e ../Makefile.package.settings) then
    sed -i -e '/^rbc_SYS/d' ../Makefile.package.settings
    inc=$(pkg-config --cflags eigen3 2>/dev/null || echo "-I/usr/include/eigen3")
    lib=$(pkg-config --libs fftw3 2>/dev/null || echo "-lfftw3")
    printf 'rbc_SYSINC = %s\nrbc_SYSLIB = %s\n' "$inc" "$lib" >> ../Makefile.package.settings
  fi
elif (test $mode = 0) then
  if (test -e ../Makefile.package) then
    sed -i -e 's/[^ \t]*rbc_SYS[^ \t]* //g' ../Makefile.package
  fi
  if (test -e ../Makefile.package.settings) then
    sed -i -e '/^rbc_SYS/d' ../Makefile.package.settings
  fi
fi
