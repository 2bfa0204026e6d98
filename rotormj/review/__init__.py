"""rotormj.review"""
