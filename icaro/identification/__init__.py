"""Identification of I.Ca.Ro.'s inertial parameters from measured motor forces.

The study (:mod:`.study`) writes summary.json; from it :mod:`.tables` builds every table once (the
report, the documents' blocks), :mod:`.prose` the sentences the documents quote, :mod:`.report`
report.html and report.pdf with the figures of :mod:`.figures`.
"""
