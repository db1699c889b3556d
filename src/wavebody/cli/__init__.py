"""The ``wavebody`` command line: case-file parser (:mod:`~wavebody.cli.case`), the run logic
(:mod:`~wavebody.cli.run`) and the argparse entry point (:mod:`~wavebody.cli.main`)."""
