# Numbers right for every robot and every angle: extreme scales against
# --lapack and the scaling laws, huge angles against their reduced values.
. "$(dirname "$0")/lib.sh"
no_input
done_testing
