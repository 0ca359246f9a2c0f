# Outputs that never harm what they replace; write errors that say why;
# signals that leave no temporary file.
. "$(dirname "$0")/lib.sh"
no_input
done_testing
