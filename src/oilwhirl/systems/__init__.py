"""Systems: equations of motion on the protocol the solvers and analyses consume."""
