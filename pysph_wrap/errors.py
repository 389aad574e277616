"""The one exception type of the package."""


class SPHError(Exception):
    """Raised for bad input, a failed run or unreadable output.

    The message is the solver's own (one line per problem) where it has one.
    ``status`` is the solver's exit status (1 bad input, 2 run failed, 3 output
    could not be written) or None for errors raised by Python itself.
    """

    def __init__(self, message, status=None):
        super().__init__(message)
        self.status = status
